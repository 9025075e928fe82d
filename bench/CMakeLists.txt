# Benchmarks: programs that print figures and ratios against a baseline measured in the same
# run. Not tests: run them by hand or through `make bench`.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE lchf_core lchf_warnings TBB::tbb)
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(detect_bench detect_bench.cpp)
target_link_libraries(detect_bench PRIVATE lchf_core lchf_warnings)
set_target_properties(detect_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(parameter_study parameter_study.cpp)
target_link_libraries(parameter_study PRIVATE lchf_core lchf_warnings opencv_imgcodecs)
set_target_properties(parameter_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(vote_diagnosis vote_diagnosis.cpp)
target_link_libraries(vote_diagnosis PRIVATE lchf_core lchf_warnings opencv_imgproc)
set_target_properties(vote_diagnosis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(verification_diagnosis verification_diagnosis.cpp)
target_link_libraries(verification_diagnosis PRIVATE lchf_core lchf_warnings opencv_imgproc)
set_target_properties(verification_diagnosis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(colour_gap colour_gap.cpp)
target_link_libraries(colour_gap PRIVATE lchf_core lchf_warnings)
set_target_properties(colour_gap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(real_frame_bench real_frame_bench.cpp)
target_link_libraries(real_frame_bench PRIVATE lchf_core lchf_warnings opencv_rgbd)
set_target_properties(real_frame_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
