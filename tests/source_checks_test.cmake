# cmake -DCHECK=<cmake/CheckSources.cmake> -DWORK=<scratch folder> -P source_checks_test.cmake
# The build's source checks on made-up trees: a clean one passes; an include from a folder above,
# a folder no library declares, a file over the limit, a test outside tests/core/<folder>/ and a
# README over 150 lines each fail, named in the message.
cmake_minimum_required(VERSION 3.20)
set(layers "|util:|geometry:|model:util|lchf:model")

function(make_tree root)
  file(REMOVE_RECURSE "${root}")
  file(WRITE "${root}/core/util/a.h" "#pragma once\n")
  file(WRITE "${root}/core/model/m.h" "#pragma once\n#include \"util/a.h\"\n#include <vector>\n")
  file(WRITE "${root}/core/lchf/d.cpp" "#include \"model/m.h\"\n#include \"util/a.h\"\n")
  file(WRITE "${root}/core/geometry/g.h" "#pragma once\n")
  file(WRITE "${root}/tests/core/lchf/d_test.cpp" "#include \"lchf/d.h\"\n")
endfunction()

function(run_check root max_lines out_result out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${root} -DLAYERS=${layers} -DMAX_LINES=${max_lines} -P ${CHECK}
                  RESULT_VARIABLE result ERROR_VARIABLE text OUTPUT_VARIABLE ignored)
  set(${out_result} ${result} PARENT_SCOPE)
  set(${out_text} "${text}" PARENT_SCOPE)
endfunction()

function(expect_failure root max_lines needle)
  run_check("${root}" ${max_lines} result text)
  if(result EQUAL 0)
    message(FATAL_ERROR "expected the check to fail for '${needle}', it passed")
  endif()
  string(FIND "${text}" "${needle}" at)
  if(at LESS 0)
    message(FATAL_ERROR "expected '${needle}' in the check's message, got:\n${text}")
  endif()
endfunction()

set(tree "${WORK}/tree")
make_tree("${tree}")
run_check("${tree}" 600 result text)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "a clean tree failed the check:\n${text}")
endif()

# util includes lchf: above it.
file(APPEND "${tree}/core/util/a.h" "#include \"lchf/d.h\"\n")
expect_failure("${tree}" 600 "core/util/a.h: includes lchf/, a folder above core/util/")
# geometry is beside model, not below it.
make_tree("${tree}")
file(APPEND "${tree}/core/model/m.h" "#include \"geometry/g.h\"\n")
expect_failure("${tree}" 600 "core/model/m.h: includes geometry/")
# A folder that is not a library.
make_tree("${tree}")
file(WRITE "${tree}/core/extra/x.h" "#pragma once\n")
expect_failure("${tree}" 600 "core/extra/ is not a library")
# A file over the limit (empty lines count).
make_tree("${tree}")
string(REPEAT "\n" 5 blank)
file(WRITE "${tree}/core/lchf/long.cpp" "int a;${blank}")
expect_failure("${tree}" 4 "core/lchf/long.cpp: 5 lines (at most 4")
run_check("${tree}" 5 result text)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "a file at the limit failed:\n${text}")
endif()
# Tests that do not mirror core's folders.
make_tree("${tree}")
file(WRITE "${tree}/tests/core/loose_test.cpp" "int b;\n")
expect_failure("${tree}" 600 "tests/core/loose_test.cpp: not in tests/core/<folder>/")
make_tree("${tree}")
file(WRITE "${tree}/tests/core/extra/x_test.cpp" "int b;\n")
expect_failure("${tree}" 600 "tests/core/extra/x_test.cpp: not in tests/core/<folder>/")
# A README over its limit (the users' page; details go to docs/).
make_tree("${tree}")
string(REPEAT "line\n" 151 long_readme)
file(WRITE "${tree}/README.md" "${long_readme}")
expect_failure("${tree}" 600 "README.md: 151 lines (at most 150")
string(REPEAT "line\n" 150 readme_at_limit)
file(WRITE "${tree}/README.md" "${readme_at_limit}")
run_check("${tree}" 600 result text)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "a README at the limit failed:\n${text}")
endif()
file(REMOVE_RECURSE "${WORK}")
message(STATUS "source checks: all cases as expected")
