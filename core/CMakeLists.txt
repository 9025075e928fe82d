# The detection core: data model, dataset I/O, rendering, detection, evaluation, annotation.
# No Qt, no VTK. One library per folder; each names the folders directly below it that it
# builds on (DEPENDS), and those are the only folders its sources may include (with theirs, and
# so on down): cmake/CheckSources.cmake fails the build otherwise. The layers, lowest first:
#   util -> model -> dataset (and geometry) -> render -> synth -> lchf -> baselines, present
#                                               render -> eval, annotation -> recording
#                                                     lchf + annotation -> proposals
# lchf_core is every folder, for the CLI, the studio, the tests and the benches.
set(LCHF_CORE_LAYERS "" CACHE INTERNAL "folder:dependency,...|... of the core's libraries")
function(lchf_core_folder folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(lchf_${folder} STATIC ${ARG_SOURCES})
  target_include_directories(lchf_${folder} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  set(below "")
  foreach(dep ${ARG_DEPENDS})
    list(APPEND below lchf_${dep})
  endforeach()
  target_link_libraries(lchf_${folder} PUBLIC ${below} ${ARG_PUBLIC_LIBS} PRIVATE lchf_warnings ${ARG_PRIVATE_LIBS})
  list(JOIN ARG_DEPENDS "," deps)
  set(LCHF_CORE_LAYERS "${LCHF_CORE_LAYERS}|${folder}:${deps}" CACHE INTERNAL "")
endfunction()

lchf_core_folder(util
  SOURCES util/error.cpp util/atomic_file.cpp)
lchf_core_folder(geometry
  SOURCES geometry/rigid3d.cpp geometry/camera.cpp geometry/depth_cloud.cpp geometry/plane_fit.cpp
  PUBLIC_LIBS Eigen3::Eigen opencv_core)
lchf_core_folder(model
  SOURCES model/object_model.cpp model/ply_check.cpp model/mesh_decimation.cpp
  DEPENDS util
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS assimp::assimp)
lchf_core_folder(dataset
  SOURCES dataset/json_fields.cpp dataset/bop_json.cpp dataset/images.cpp dataset/dataset.cpp dataset/results_csv.cpp dataset/add_model.cpp dataset/frame_job.cpp dataset/frame_list.cpp dataset/results_merge.cpp
  DEPENDS model geometry
  PUBLIC_LIBS nlohmann_json::nlohmann_json opencv_core
  PRIVATE_LIBS opencv_imgcodecs opencv_imgproc)
lchf_core_folder(render
  SOURCES render/rasterizer.cpp render/face_winding.cpp render/overlay.cpp render/gt_overlay.cpp render/visibility.cpp render/viewpoints.cpp render/viewpoint_option_table.cpp render/heat_map.cpp render/hypothesis_overlay.cpp
  DEPENDS dataset
  PUBLIC_LIBS opencv_core
  PRIVATE_LIBS opencv_imgproc)
lchf_core_folder(synth
  SOURCES synth/mesh_builder.cpp synth/bundled_objects.cpp synth/scene_generator.cpp synth/shard_merge.cpp synth/model_objects.cpp synth/real_background.cpp synth/sensor_model.cpp
  DEPENDS render
  PRIVATE_LIBS opencv_imgproc)
lchf_core_folder(lchf
  SOURCES lchf/modalities.cpp lchf/patch.cpp lchf/patch_probe.cpp lchf/verification.cpp lchf/placed_agreement.cpp lchf/pose_search.cpp lchf/pose_search_cache.cpp lchf/revolution_axis_cache.cpp lchf/winding_cache.cpp lchf/near_symmetry.cpp lchf/votes.cpp lchf/vote_cache.cpp lchf/vote_peaks.cpp lchf/training_data.cpp lchf/forest.cpp lchf/forest_io.cpp lchf/background_prior.cpp lchf/candidate_verification.cpp lchf/leaf_colour.cpp lchf/descent.cpp lchf/explaining_away.cpp lchf/detector.cpp lchf/detector_model.cpp lchf/detector_option_table.cpp lchf/train_option_table.cpp lchf/detector_presets.cpp lchf/trace_io.cpp lchf/icp_refine.cpp lchf/hypothesis_finishing.cpp lchf/train_object.cpp lchf/detect_frame.cpp
  DEPENDS synth
  PRIVATE_LIBS opencv_imgproc TBB::tbb Threads::Threads ZLIB::ZLIB pcl_common pcl_kdtree pcl_search pcl_registration)
lchf_core_folder(baselines
  SOURCES baselines/depth_consistency.cpp baselines/linemod_baseline.cpp baselines/ppf_baseline.cpp
  DEPENDS lchf
  PRIVATE_LIBS opencv_imgproc opencv_rgbd opencv_surface_matching)
lchf_core_folder(eval
  SOURCES eval/pose_error.cpp eval/vsd.cpp eval/matching.cpp eval/evaluate.cpp eval/match_parts.cpp eval/plots.cpp eval/report_writer.cpp
  DEPENDS render
  PRIVATE_LIBS opencv_imgproc pcl_common pcl_kdtree pcl_search)
lchf_core_folder(annotation
  SOURCES annotation/keypoint_lift.cpp annotation/rigid_fit.cpp annotation/sequence_registration.cpp annotation/point_icp.cpp annotation/registration_icp.cpp annotation/fused_cloud.cpp annotation/instance_placement.cpp annotation/project_io.cpp annotation/project_registration.cpp annotation/bop_export.cpp annotation/annotation_overlay.cpp annotation/camera_tracking.cpp annotation/pose_graph.cpp annotation/rgbd_alignment.cpp
  DEPENDS render
  PRIVATE_LIBS opencv_imgproc opencv_calib3d opencv_features2d opencv_rgbd TBB::tbb pcl_common pcl_kdtree pcl_search pcl_registration)
lchf_core_folder(recording
  SOURCES recording/recording_source.cpp recording/camera_calibration.cpp recording/recording_import.cpp
  DEPENDS annotation
  PRIVATE_LIBS opencv_imgproc opencv_calib3d)
lchf_core_folder(proposals
  SOURCES proposals/symmetric_pose.cpp proposals/detection_clustering.cpp proposals/instance_proposals.cpp
  DEPENDS annotation lchf)
lchf_core_folder(present
  SOURCES present/presentation_frame.cpp present/sequence_writer.cpp
  DEPENDS lchf
  PRIVATE_LIBS opencv_imgproc opencv_imgcodecs opencv_videoio)

# The layer and file-length checks run on every build, before any of the core compiles.
add_custom_target(lchf_source_checks ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DLAYERS=${LCHF_CORE_LAYERS} -DMAX_LINES=600
          -P ${CMAKE_SOURCE_DIR}/cmake/CheckSources.cmake
  COMMENT "Checking the core's layers and the length of every source file"
  VERBATIM)
add_dependencies(lchf_util lchf_source_checks)

add_library(lchf_core INTERFACE)
target_link_libraries(lchf_core INTERFACE lchf_baselines lchf_present lchf_eval lchf_annotation lchf_recording lchf_proposals)

# PCL's ICP templates, instantiated here, trip GCC 12's -Warray-bounds inside Eigen's SSE loads
# (a false positive on Eigen::Vector3f reads); the warning is not about our code.
set_source_files_properties(lchf/icp_refine.cpp annotation/point_icp.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
