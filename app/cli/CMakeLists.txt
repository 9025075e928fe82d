# The `lchf` command-line tool: core only, never Qt.
# The flags made from the core's option tables, in a library of their own so the tests can walk
# them (tests/cli).
add_library(lchf_cli_flags STATIC detector_flags.cpp train_flags.cpp)
target_include_directories(lchf_cli_flags PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lchf_cli_flags PUBLIC lchf_core CLI11::CLI11 PRIVATE lchf_warnings)

add_executable(lchf main.cpp info_command.cpp synth_command.cpp preview_command.cpp train_command.cpp detect_command.cpp frame_job_cli.cpp merge_command.cpp eval_command.cpp models_command.cpp baseline_command.cpp import_command.cpp track_command.cpp propose_command.cpp progress_bar.cpp)
target_link_libraries(lchf PRIVATE lchf_core lchf_cli_flags lchf_warnings CLI11::CLI11 opencv_imgproc)
set_target_properties(lchf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
