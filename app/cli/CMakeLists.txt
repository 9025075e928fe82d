# The `lchf` command-line tool: core only, never Qt.
add_executable(lchf main.cpp info_command.cpp synth_command.cpp preview_command.cpp train_command.cpp detect_command.cpp eval_command.cpp models_command.cpp baseline_command.cpp progress_bar.cpp)
target_link_libraries(lchf PRIVATE lchf_core lchf_warnings CLI11::CLI11 opencv_imgproc)
set_target_properties(lchf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
