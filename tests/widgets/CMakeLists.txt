# Widget tests: they open real windows, so CTest runs them under xvfb-run (see the Makefile).
set(CMAKE_AUTOMOC ON)
add_executable(widget_tests
  widget_test_main.cpp
  main_window_test.cpp
  inspector_test.cpp
  detector_form_test.cpp
  train_dialog_test.cpp
  detection_model_test.cpp
  annotation_session_test.cpp
  annotation_panel_test.cpp
  annotate_recording_test.cpp
  no_qt5_test.cpp
)
target_link_libraries(widget_tests PRIVATE lchf_widgets lchf_test_support lchf_warnings Qt6::Test GTest::gtest
                      VTK::RenderingCore opencv_imgproc opencv_videoio)
target_compile_definitions(widget_tests PRIVATE LCHF_SHARED_DATA="${LCHF_SHARED_DATA}"
                           LCHF_STUDIO_BINARY="$<TARGET_FILE:lchf-studio>")
# RUN_SERIAL: the GUI tests share one X server and time their own responsiveness.
# PRE_TEST: listing the tests runs the binary, which needs the X server ctest runs under.
gtest_discover_tests(widget_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui RUN_SERIAL TRUE)
