# Compiler warnings and sanitizers for the project's own targets (not for third-party headers).
add_library(lchf_warnings INTERFACE)
target_compile_options(lchf_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
# GCC 12 at -O3 reports -Wrestrict inside libstdc++'s std::string operator+ (GCC bug 105329,
# a false positive fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(lchf_warnings INTERFACE -Wno-restrict)
endif()
if(LCHF_WERROR)
  target_compile_options(lchf_warnings INTERFACE -Werror)
endif()
if(LCHF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LCHF_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  # clang's float-cast-overflow too, which GCC's UBSan does not check.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(LCHF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
