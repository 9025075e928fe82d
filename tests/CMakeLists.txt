find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared real data lives; tests that need it skip when it is absent.
set(LCHF_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with lmo_scene2_rgb")

# Temporary folders, the shared-data location, small meshes: used by every test binary.
add_library(lchf_test_support STATIC core/test_support.cpp core/recording_writer.cpp)
target_include_directories(lchf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(lchf_test_support PUBLIC lchf_core GTest::gtest PRIVATE lchf_warnings opencv_imgcodecs)
target_compile_definitions(lchf_test_support PRIVATE LCHF_SHARED_DATA="${LCHF_SHARED_DATA}")

add_executable(core_tests
  core/test_main.cpp
  core/error_test.cpp
  core/atomic_file_test.cpp
  core/rigid3d_test.cpp
  core/object_model_test.cpp
  core/bop_json_test.cpp
  core/images_test.cpp
  core/dataset_test.cpp
  core/results_csv_test.cpp
  core/rasterizer_test.cpp
  core/lmo_real_data_test.cpp
  core/bundled_objects_test.cpp
  core/scene_generator_test.cpp
  core/synth_real_test.cpp
  core/synth_shard_test.cpp
  core/shard_commands_test.cpp
  core/real_rgbd_test.cpp
  core/bad_input_regression_test.cpp
  core/detect_command_test.cpp
  core/detector_presets_test.cpp
  core/visibility_test.cpp
  core/viewpoints_test.cpp
  core/sensor_model_test.cpp
  core/modalities_test.cpp
  core/patch_test.cpp
  core/forest_test.cpp
  core/detector_e2e_test.cpp
  core/train_detect_pipeline_test.cpp
  core/presentation_test.cpp
  core/baselines_test.cpp
  core/report_writer_test.cpp
  core/keypoint_lift_test.cpp
  core/rigid_fit_test.cpp
  core/sequence_registration_test.cpp
  core/instance_placement_test.cpp
  core/annotation_project_test.cpp
  core/annotation_bop_export_test.cpp
  core/registration_icp_test.cpp
  core/annotation_e2e_test.cpp
  core/instance_proposals_test.cpp
  core/proposal_e2e_test.cpp
  core/propose_command_test.cpp
  core/annotation_overlay_test.cpp
  core/add_model_test.cpp
  core/eval_metrics_test.cpp
  core/vsd_test.cpp
  core/eval_shard_test.cpp
  core/placed_agreement_test.cpp
  core/revolution_axis_cache_test.cpp
  core/pose_search_test.cpp
  core/background_prior_test.cpp
  core/near_symmetry_test.cpp
  core/explain_away_test.cpp
  core/detector_savings_test.cpp
  core/silhouette_evidence_test.cpp
  core/mesh_decimation_test.cpp
  core/pose_search_cache_test.cpp
  core/frame_job_test.cpp
  core/detector_model_test.cpp
  core/results_merge_test.cpp
  core/camera_tracking_test.cpp
  core/recording_import_test.cpp
  cli/detector_flags_test.cpp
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
