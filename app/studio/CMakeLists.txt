add_executable(lchf-studio main.cpp)
target_link_libraries(lchf-studio PRIVATE lchf_widgets lchf_warnings)
set_target_properties(lchf-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
