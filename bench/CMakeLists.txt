# Benchmarks: programs that print figures and ratios against a baseline measured in the same
# run. Not tests: run them by hand or through `make bench`.
function(lchf_bench name)  # name.cpp, linked with the core and the extra libraries given
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lchf_core lchf_warnings ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

lchf_bench(render_bench TBB::tbb)
lchf_bench(detect_bench)
lchf_bench(parameter_study opencv_imgcodecs)
lchf_bench(vote_diagnosis opencv_imgproc)
lchf_bench(verification_diagnosis opencv_imgproc)
lchf_bench(colour_gap)
lchf_bench(real_frame_bench opencv_rgbd)
lchf_bench(tracking_bench)
