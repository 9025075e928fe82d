find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared real data lives; tests that need it skip when it is absent.
set(LCHF_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with lmo_scene2_rgb")

# Temporary folders, the shared-data location, small meshes: used by every test binary.
add_library(lchf_test_support STATIC support/test_support.cpp support/recording_writer.cpp)
target_include_directories(lchf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lchf_test_support PUBLIC lchf_core GTest::gtest PRIVATE lchf_warnings opencv_imgcodecs)
target_compile_definitions(lchf_test_support PRIVATE LCHF_SHARED_DATA="${LCHF_SHARED_DATA}")

add_executable(core_tests
  support/test_main.cpp
  # tests/core mirrors core/: one folder of tests per library
  core/util/error_test.cpp
  core/util/atomic_file_test.cpp
  core/geometry/rigid3d_test.cpp
  core/model/object_model_test.cpp
  core/model/mesh_decimation_test.cpp
  core/dataset/bop_json_test.cpp
  core/dataset/images_test.cpp
  core/dataset/dataset_test.cpp
  core/dataset/results_csv_test.cpp
  core/dataset/results_merge_test.cpp
  core/dataset/frame_job_test.cpp
  core/dataset/bad_input_regression_test.cpp
  core/dataset/lmo_real_data_test.cpp
  core/dataset/bundled_objects_test.cpp
  core/dataset/add_model_test.cpp
  core/render/rasterizer_test.cpp
  core/render/face_winding_test.cpp
  core/render/viewpoints_test.cpp
  core/render/visibility_test.cpp
  core/synth/scene_generator_test.cpp
  core/synth/synth_real_test.cpp
  core/synth/synth_shard_test.cpp
  core/synth/sensor_model_test.cpp
  core/lchf/detector_presets_test.cpp
  core/lchf/modalities_test.cpp
  core/lchf/patch_test.cpp
  core/lchf/forest_test.cpp
  core/lchf/detector_e2e_test.cpp
  core/lchf/train_detect_pipeline_test.cpp
  core/lchf/placed_agreement_test.cpp
  core/lchf/revolution_axis_cache_test.cpp
  core/lchf/winding_cache_test.cpp
  core/lchf/pose_search_test.cpp
  core/lchf/background_prior_test.cpp
  core/lchf/near_symmetry_test.cpp
  core/lchf/explain_away_test.cpp
  core/lchf/detector_savings_test.cpp
  core/lchf/silhouette_evidence_test.cpp
  core/lchf/pose_search_cache_test.cpp
  core/lchf/detector_model_test.cpp
  core/lchf/real_rgbd_test.cpp
  core/baselines/baselines_test.cpp
  core/eval/report_writer_test.cpp
  core/eval/eval_metrics_test.cpp
  core/eval/vsd_test.cpp
  core/eval/eval_shard_test.cpp
  core/annotation/keypoint_lift_test.cpp
  core/annotation/rigid_fit_test.cpp
  core/annotation/sequence_registration_test.cpp
  core/annotation/instance_placement_test.cpp
  core/annotation/annotation_project_test.cpp
  core/annotation/annotation_bop_export_test.cpp
  core/annotation/registration_icp_test.cpp
  core/annotation/annotation_e2e_test.cpp
  core/annotation/annotation_overlay_test.cpp
  core/annotation/camera_tracking_test.cpp
  core/proposals/instance_proposals_test.cpp
  core/proposals/proposal_e2e_test.cpp
  core/present/presentation_test.cpp
  core/recording/recording_import_test.cpp
  # the command line (app/cli)
  cli/detector_flags_test.cpp
  cli/train_flags_test.cpp
  cli/detect_command_test.cpp
  cli/shard_commands_test.cpp
  cli/propose_command_test.cpp
)
target_link_libraries(core_tests PRIVATE lchf_core lchf_cli_flags lchf_test_support lchf_warnings GTest::gtest GTest::gmock
                      opencv_imgproc opencv_imgcodecs opencv_videoio)
target_compile_definitions(core_tests PRIVATE LCHF_SHARED_DATA="${LCHF_SHARED_DATA}" LCHF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           LCHF_LCHF_BINARY="$<TARGET_FILE:lchf>")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

if(LCHF_BUILD_GUI)
  add_subdirectory(widgets)
endif()

# The build's layer and file-length checks (cmake/CheckSources.cmake) on made-up trees.
add_test(NAME SourceChecks.CatchUpwardIncludesUndeclaredFoldersAndLongFiles
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_SOURCE_DIR}/cmake/CheckSources.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/source_checks_work -P ${CMAKE_CURRENT_SOURCE_DIR}/source_checks_test.cmake)
