# Qt6 + VTK views and tools. Qt5 must never enter this link (see docs/platform-notes.md).
set(CMAKE_AUTOMOC ON)
add_library(lchf_widgets STATIC
  vtk_view.cpp
  vtk_conversions.cpp
  frame_view_3d.cpp
  image_view.cpp
  main_window.cpp
  main_window_detection.cpp
  detection_model.cpp
  main_window_presentation.cpp
  main_window_import.cpp
  import_recording_dialog.cpp
  background_task.cpp
  detector_form.cpp
  train_dialog.cpp
  hypothesis_table.cpp
  inspector_view.cpp
  presentation_window.cpp
  annotation_session.cpp
  annotation_panel.cpp
  annotation_panel_instances.cpp
  annotation_panel_views.cpp
  annotation_panel_keypoints.cpp
  annotation_panel_proposals.cpp
  proposal_tool.cpp
  keypoint_tool.cpp
  instance_tool.cpp
  instance_gizmo.cpp
  magnifier.cpp
)
target_include_directories(lchf_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lchf_widgets
  PUBLIC lchf_core Qt6::Widgets Qt6::OpenGLWidgets VTK::CommonCore VTK::CommonDataModel VTK::CommonMath
  PRIVATE lchf_warnings Qt6::OpenGL opencv_imgproc
          VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::InteractionStyle VTK::InteractionWidgets VTK::RenderingAnnotation)
vtk_module_autoinit(TARGETS lchf_widgets MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::InteractionWidgets)
