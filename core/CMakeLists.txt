# The detection core: data model, dataset I/O, rendering. No Qt, no VTK.
add_library(lchf_core STATIC
  util/error.cpp
  util/atomic_file.cpp
  geometry/rigid3d.cpp
  geometry/camera.cpp
  geometry/depth_cloud.cpp
  geometry/plane_fit.cpp
  model/object_model.cpp
  model/ply_check.cpp
  model/mesh_decimation.cpp
  dataset/json_fields.cpp
  dataset/bop_json.cpp
  dataset/images.cpp
  dataset/dataset.cpp
  dataset/results_csv.cpp
  dataset/add_model.cpp
  render/rasterizer.cpp
  render/overlay.cpp
  render/gt_overlay.cpp
  render/visibility.cpp
  render/viewpoints.cpp
  render/heat_map.cpp
  render/hypothesis_overlay.cpp
  synth/mesh_builder.cpp
  synth/bundled_objects.cpp
  synth/scene_generator.cpp
  synth/model_objects.cpp
  synth/real_background.cpp
  synth/sensor_model.cpp
  lchf/modalities.cpp
  lchf/patch.cpp
  lchf/patch_probe.cpp
  lchf/verification.cpp
  lchf/placed_agreement.cpp
  lchf/pose_search.cpp
  lchf/pose_search_cache.cpp
  lchf/revolution_axis_cache.cpp
  lchf/near_symmetry.cpp
  lchf/votes.cpp
  lchf/vote_peaks.cpp
  lchf/training_data.cpp
  lchf/forest.cpp
  lchf/forest_io.cpp
  lchf/background_prior.cpp
  lchf/candidate_verification.cpp
  lchf/leaf_colour.cpp
  lchf/detector.cpp
  lchf/detector_option_table.cpp
  lchf/detector_presets.cpp
  lchf/trace_io.cpp
  lchf/icp_refine.cpp
  lchf/train_object.cpp
  lchf/detect_frame.cpp
  present/presentation_frame.cpp
  present/sequence_writer.cpp
  baselines/depth_consistency.cpp
  baselines/linemod_baseline.cpp
  baselines/ppf_baseline.cpp
  eval/pose_error.cpp
  eval/vsd.cpp
  eval/matching.cpp
  eval/evaluate.cpp
  eval/plots.cpp
  eval/report_writer.cpp
  annotation/keypoint_lift.cpp
  annotation/rigid_fit.cpp
  annotation/sequence_registration.cpp
  annotation/point_icp.cpp
  annotation/registration_icp.cpp
  annotation/fused_cloud.cpp
  annotation/instance_placement.cpp
  annotation/project_io.cpp
  annotation/project_registration.cpp
  annotation/bop_export.cpp
  annotation/annotation_overlay.cpp
)
target_include_directories(lchf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lchf_core
  PUBLIC Eigen3::Eigen opencv_core nlohmann_json::nlohmann_json
  PRIVATE lchf_warnings opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_rgbd opencv_surface_matching assimp::assimp TBB::tbb Threads::Threads
          pcl_common pcl_kdtree pcl_search pcl_registration)
# PCL's ICP templates, instantiated here, trip GCC 12's -Warray-bounds inside Eigen's SSE loads
# (a false positive on Eigen::Vector3f reads); the warning is not about our code.
set_source_files_properties(lchf/icp_refine.cpp annotation/point_icp.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
