# libFuzzer targets (LCHF_FUZZ, clang): one per parser of untrusted input. Each links the core
# built with ASan, UBSan (with float-cast-overflow) and coverage; `make fuzz` runs them.
# Each links only the core folder its parser lives in (and what that builds on), so the
# instrumented build compiles no more than the parsers need.
set(LCHF_FUZZ_TARGETS bop_json ply image forest results project recording)
set(lib_bop_json lchf_dataset)
set(lib_ply lchf_model)
set(lib_image lchf_dataset)
set(lib_forest lchf_lchf)
set(lib_results lchf_dataset)
set(lib_project lchf_annotation)
set(lib_recording lchf_recording)
foreach(target ${LCHF_FUZZ_TARGETS})
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ${lib_${target}})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
# The valid seeds the generated dataset does not give (an annotation project).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE lchf_annotation)
set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
add_custom_target(fuzz_targets)
add_dependencies(fuzz_targets fuzz_make_seeds)
foreach(target ${LCHF_FUZZ_TARGETS})
  add_dependencies(fuzz_targets fuzz_${target})
endforeach()
