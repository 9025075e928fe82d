// The scripted annotation of issue 7: a generated handheld sequence whose truth is known is
// annotated the way a user would in the studio, every click and button press counted:
//   keypoints clicked at the true projections of scene points (+1 px noise), at most 5 shared
//   by any pair of frames, lifted from the generated (noisy) depth; all frames registered
//   jointly from the keypoints, then refined jointly on the depth images (one button); each
//   instance placed from 3 point pairs (3 mm noise) and refined by ICP on the fused cloud; the
//   scene exported to BOP and compared with the generator's ground truth.
// The keypoint registration alone is printed too: with 1 px clicks it ends near 2 mm / 0.26
// degrees (worst frame), at the targets' edge; the depth refinement brings it well inside.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "annotation/bop_export.h"
#include "annotation/fused_cloud.h"
#include "annotation/instance_placement.h"
#include "annotation/keypoint_lift.h"
#include "annotation/project.h"
#include "annotation/project_registration.h"
#include "annotation/registration_icp.h"
#include "annotation/sequence_registration.h"
#include "dataset/bop_json.h"
#include "dataset/dataset.h"
#include "dataset/images.h"
#include "eval/pose_error.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::annotation {
namespace {

constexpr int kFrames = 20;
constexpr int kMaxSharedPerPair = 5;
constexpr int kReference = kFrames / 2;  // the middle of the sweep: shortest distances to the ends

struct Candidate {
  Eigen::Vector3d world;   // true position (generator's world)
  Eigen::Vector3d normal;  // true outward normal (world)
};

// A user clicks a point only where it is plainly visible: in front of the camera, well inside
// the image, facing the camera, and with the measured depth around it agreeing with the true
// depth (not occluded, not on an edge, not in a hole).
bool clickable(const Candidate& c, const Rigid3d& cam_from_world, const Intrinsics& k, const cv::Mat& depth) {
  const Eigen::Vector3d p = cam_from_world * c.world;
  if (p.z() < 100.0) return false;
  const Eigen::Vector3d n = cam_from_world.rotation * c.normal;
  if (n.dot(-p.normalized()) < 0.35) return false;
  const Eigen::Vector2d uv = k.project(p);
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  if (u < 15 || v < 15 || u >= depth.cols - 15 || v >= depth.rows - 15) return false;
  int agree = 0;
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const float z = depth.at<float>(v + dy, u + dx);
      agree += z > 0.0f && std::abs(z - p.z()) < 12.0;
    }
  }
  return agree >= 40;  // of 49
}

TEST(AnnotationEndToEnd, ScriptedAnnotationOfAGeneratedHandheldSequenceMatchesTheTruth) {
  const auto started = std::chrono::steady_clock::now();
  test::TempDir dir;
  synth::SceneGeneratorOptions options;
  options.object_ids = {1, 2, 3, 4, 5};
  options.instances_per_object = 1;
  options.frames_per_scene = kFrames;
  options.seed = 7;
  synth::generateDataset(dir / "data", options);
  const auto generated = std::chrono::steady_clock::now();
  const auto dataset = Dataset::open(dir / "data");
  const auto scene = dataset->scene(0);
  ASSERT_EQ(static_cast<int>(scene->imageIds().size()), kFrames);
  std::vector<Frame> frames;
  for (int im_id : scene->imageIds()) frames.push_back(dataset->loadFrame(0, im_id));
  // The truth, from the generator's files; used only to script the clicks and to check.
  std::vector<Rigid3d> true_cam_from_world;
  for (const Frame& f : frames) {
    ASSERT_TRUE(f.camera.cam_from_world.has_value());
    true_cam_from_world.push_back(*f.camera.cam_from_world);
  }
  const std::vector<GtInstance>& reference_gt = frames[kReference].gt;
  ASSERT_EQ(reference_gt.size(), 5u);
  std::vector<Rigid3d> true_world_from_model;
  for (const GtInstance& g : reference_gt) {
    true_world_from_model.push_back(true_cam_from_world[kReference].inverse() * g.cam_from_model);
  }

  // Scene points a user might click: a grid on the table top and vertices of the objects.
  std::mt19937_64 rng(2024);
  std::vector<Candidate> candidates;
  for (double x = -380; x <= 380; x += 38) {
    for (double y = -380; y <= 380; y += 38) candidates.push_back({{x, y, 0.0}, {0, 0, 1}});
  }
  for (size_t i = 0; i < reference_gt.size(); ++i) {
    const auto model = dataset->model(reference_gt[i].obj_id);
    for (size_t v = 0; v < model->vertices.size(); v += std::max<size_t>(1, model->vertices.size() / 60)) {
      const Eigen::Vector3d n = model->normals.empty() ? Eigen::Vector3d(Eigen::Vector3d::UnitZ()) : Eigen::Vector3d(model->normals[v].cast<double>());
      candidates.push_back({true_world_from_model[i] * model->vertices[v].cast<double>(),
                            true_world_from_model[i].rotation * n});
    }
  }
  std::shuffle(candidates.begin(), candidates.end(), rng);

  // Which frames each keypoint is clicked in: few frames per keypoint, spread over the sweep,
  // never more than kMaxSharedPerPair keypoints shared by any two frames.
  AnnotationProject project;
  project.dataset_root = dataset->root();
  project.scene_id = 0;
  project.reference_im_id = kReference;
  int actions = 0;
  int failed_lifts = 0;
  // How good the lifted points are (against the truth): along the ray, across it, and along
  // the ray once the depth gradient has moved the measured depth to the true pixel.
  double sq_along = 0.0, sq_across = 0.0, sq_corrected = 0.0;
  int lifted_count = 0;
  std::vector<std::vector<int>> shared(kFrames, std::vector<int>(kFrames, 0));
  std::vector<int> per_frame(kFrames, 0);
  std::normal_distribution<double> pixel_noise(0.0, 1.0);
  // 12 keypoints per frame, each clicked in up to 4 frames. With 8 the registration still meets
  // the targets but one instance of seed 8 ends at 2.3% ADD; 12 passes seeds 7 to 10.
  const int target_per_frame = 12, frames_per_keypoint = 4;
  for (const Candidate& c : candidates) {
    if (*std::min_element(per_frame.begin(), per_frame.end()) >= target_per_frame) break;
    std::vector<int> visible;
    for (int f = 0; f < kFrames; ++f) {
      if (clickable(c, true_cam_from_world[f], frames[f].camera.intrinsics, frames[f].depth_mm)) visible.push_back(f);
    }
    std::stable_sort(visible.begin(), visible.end(), [&](int a, int b) { return per_frame[a] < per_frame[b]; });
    std::vector<int> chosen;
    for (int f : visible) {
      if (static_cast<int>(chosen.size()) == frames_per_keypoint) break;
      if (per_frame[f] >= target_per_frame + 4) continue;
      bool fits = true;
      for (int g : chosen) fits &= shared[f][g] < kMaxSharedPerPair;
      if (fits) chosen.push_back(f);
    }
    if (chosen.size() < 2) continue;
    Keypoint keypoint;
    for (int f : chosen) {
      const Intrinsics& k = frames[f].camera.intrinsics;
      const Eigen::Vector3d truth = true_cam_from_world[f] * c.world;
      const Eigen::Vector2d click = k.project(truth) + Eigen::Vector2d(pixel_noise(rng), pixel_noise(rng));
      ++actions;  // one click
      const LiftResult lifted = liftKeypoint(frames[f].depth_mm, k, click);
      keypoint.observations[f].pixel = click;
      if (!lifted.ok()) {
        ++failed_lifts;
        continue;
      }
      keypoint.observations[f].lifted = LiftedPoint{*lifted.point_in_cam, lifted.depth_gradient, lifted.plane_rmse_mm};
      const Eigen::Vector3d e = *lifted.point_in_cam - truth;
      const double along = e.dot(truth.normalized());
      sq_along += along * along;
      sq_across += (e - along * truth.normalized()).squaredNorm() / 2.0;
      const double corrected = lifted.depth_mm + lifted.depth_gradient.dot(k.project(truth) - click) - truth.z();
      sq_corrected += corrected * corrected;
      ++lifted_count;
    }
    for (int f : chosen) {
      ++per_frame[f];
      for (int g : chosen) shared[f][g] += f != g;
    }
    project.keypoints[project.nextKeypointId()] = std::move(keypoint);
  }
  int max_shared = 0;
  for (int f = 0; f < kFrames; ++f)
    for (int g = 0; g < kFrames; ++g) max_shared = std::max(max_shared, shared[f][g]);
  EXPECT_LE(max_shared, kMaxSharedPerPair);
  const int keypoint_clicks = actions;

  // Errors of the registration in the generator's world, which the reference camera's true
  // pose ties to ours: rotation, translation as BOP stores it (cam_t_w2c, i.e. where the
  // world origin at the scene centre is seen) and of the camera centre.
  const Rigid3d true_reference_from_world = true_cam_from_world[kReference];
  struct PoseErrors {
    double t_mm = 0.0, centre_mm = 0.0, deg = 0.0;
  };
  auto registrationErrors = [&]() {
    PoseErrors worst;
    for (int f = 0; f < kFrames; ++f) {
      const Rigid3d estimate = project.cameras.at(f).world_from_cam.inverse() * true_reference_from_world;
      worst.t_mm = std::max(worst.t_mm, (estimate.translation - true_cam_from_world[f].translation).norm());
      worst.centre_mm = std::max(worst.centre_mm, (estimate.inverse().translation - true_cam_from_world[f].inverse().translation).norm());
      worst.deg = std::max(worst.deg, rotationAngleDeg(estimate.rotation, true_cam_from_world[f].rotation));
    }
    return worst;
  };

  // Register from the keypoints.
  std::map<int, Intrinsics> intrinsics;
  for (const Frame& f : frames) intrinsics[f.im_id] = f.camera.intrinsics;
  ++actions;  // "register"
  // The studio re-solves this after every click (the residual tables): its time is the lag of
  // a click on a full sequence.
  const auto solve_started = std::chrono::steady_clock::now();
  const RegistrationResult registration = registerSequence(sightingsOf(project), intrinsics, kReference);
  const double solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - solve_started).count();
  ASSERT_TRUE(registration.ok()) << registration.failure;
  applyRegistration(&project, registration, timestampNow());
  ASSERT_EQ(static_cast<int>(project.cameras.size()), kFrames);
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_FALSE(registration.frames.at(f).badlyConstrained())
        << "frame " << f << ": " << registration.frames.at(f).warnings.front();
  }
  const PoseErrors keypoint_errors = registrationErrors();

  // Refine on the depth images.
  ++actions;  // "refine registration with ICP"
  std::vector<RegisteredDepth> keypoint_views;
  for (const Frame& f : frames) {
    keypoint_views.push_back({f.im_id, f.depth_mm, f.camera.intrinsics, project.cameras.at(f.im_id).world_from_cam});
  }
  const auto dense_started = std::chrono::steady_clock::now();
  const RegistrationIcpResult dense = refineRegistrationWithIcp(keypoint_views, kReference);
  const double dense_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - dense_started).count();
  for (const auto& [im_id, r] : dense.frames) EXPECT_TRUE(r.failure.empty()) << "frame " << im_id << ": " << r.failure;
  for (const auto& [im_id, pose] : dense.world_from_cam) {
    if (im_id != kReference) project.cameras[im_id] = {pose, Provenance::kIcp, timestampNow()};
  }
  const PoseErrors errors = registrationErrors();
  EXPECT_LT(errors.t_mm, 2.0);
  EXPECT_LT(errors.deg, 0.3);

  // Place every instance from 3 point pairs, then ICP on the fused cloud.
  std::vector<RegisteredDepth> views;
  for (const Frame& f : frames) views.push_back({f.im_id, f.depth_mm, f.camera.intrinsics, project.cameras.at(f.im_id).world_from_cam});
  const OrientedCloud fused = fuseRegisteredOrientedClouds(views, 2);
  std::normal_distribution<double> pick_noise(0.0, 3.0);
  std::vector<double> add_initial_pct, add_icp_pct;
  for (size_t i = 0; i < reference_gt.size(); ++i) {
    const auto model = dataset->model(reference_gt[i].obj_id);
    const ModelInfo& info = dataset->modelsInfo().at(reference_gt[i].obj_id);
    // Three well spread model points on the visible upper part (a user picks distinct corners).
    // The highest point in the world, then the points farthest from those already picked.
    std::vector<Eigen::Vector3d> model_points{model->vertices.front().cast<double>()};
    for (const auto& v : model->vertices) {
      if ((true_world_from_model[i] * v.cast<double>()).z() > (true_world_from_model[i] * model_points[0]).z()) {
        model_points[0] = v.cast<double>();
      }
    }
    while (model_points.size() < 3) {
      Eigen::Vector3d farthest = model_points[0];
      double best = -1.0;
      for (const auto& v : model->vertices) {
        if ((true_world_from_model[i] * v.cast<double>()).z() < 15.0) continue;  // not the part on the table
        double d = 1e9;
        for (const auto& m : model_points) d = std::min(d, (v.cast<double>() - m).norm());
        if (d > best) {
          best = d;
          farthest = v.cast<double>();
        }
      }
      model_points.push_back(farthest);
    }
    std::vector<Eigen::Vector3d> scene_points;
    for (const auto& m : model_points) {
      const Eigen::Vector3d in_reference = true_reference_from_world * (true_world_from_model[i] * m);
      scene_points.push_back(in_reference + Eigen::Vector3d(pick_noise(rng), pick_noise(rng), pick_noise(rng)));
    }
    actions += 6 + 1;  // 3 picks on the mesh, 3 on the cloud, "fit"
    const PlacementResult placed = placeFromPointPairs(model_points, scene_points);
    ASSERT_TRUE(placed.ok()) << placed.failure;
    ++actions;  // "ICP (fused cloud)"
    const InstanceFit fit = refineInstanceWithIcp(*model, placed.world_from_model, fused, views);
    ASSERT_TRUE(fit.ok()) << fit.failure;
    project.instances[project.nextInstanceId()] = {reference_gt[i].obj_id, fit.world_from_model, Provenance::kIcp, timestampNow()};
    const auto points = eval::evaluationPoints(*model);
    const Rigid3d truth = reference_gt[i].cam_from_model;
    const Rigid3d reference_from_world_est = project.cameras.at(kReference).world_from_cam.inverse();
    add_initial_pct.push_back(100.0 * eval::poseError(points, info.isSymmetric(), reference_from_world_est * placed.world_from_model, truth) / info.diameter);
    add_icp_pct.push_back(100.0 * eval::poseError(points, info.isSymmetric(), reference_from_world_est * fit.world_from_model, truth) / info.diameter);
    EXPECT_LT(add_icp_pct.back(), 2.0) << "instance " << i << " (obj " << reference_gt[i].obj_id << "), ICP rmse "
                                       << fit.rmse_mm << " mm, inliers " << fit.inlier_fraction;
  }

  // Export and compare with the generator's ground truth in every frame.
  ++actions;  // "export"
  const auto out = dir / "export" / "000000";
  const ExportSummary summary = exportBopScene(project, *dataset, out);
  EXPECT_EQ(summary.frames, kFrames);
  EXPECT_TRUE(summary.unregistered.empty());
  const SceneGt exported_gt = bop::readSceneGt(out / "scene_gt.json");
  const SceneCameras exported_cameras = bop::readSceneCameras(out / "scene_camera.json");
  const SceneGtInfo exported_info = bop::readSceneGtInfo(out / "scene_gt_info.json");
  double worst_export_add_pct = 0.0, worst_visib_fract = 0.0, worst_export_t = 0.0, worst_export_deg = 0.0;
  double worst_mask_iou = 1.0;
  for (const Frame& f : frames) {
    ASSERT_EQ(exported_gt.at(f.im_id).size(), f.gt.size());
    const SceneCamera& camera = exported_cameras.at(f.im_id);
    EXPECT_EQ(camera.intrinsics.matrix(), f.camera.intrinsics.matrix());
    EXPECT_EQ(camera.depth_scale, f.camera.depth_scale);
    ASSERT_TRUE(camera.cam_from_world.has_value());
    const Rigid3d cam_from_true_world = *camera.cam_from_world * true_reference_from_world;
    worst_export_t = std::max(worst_export_t, (cam_from_true_world.translation - f.camera.cam_from_world->translation).norm());
    worst_export_deg = std::max(worst_export_deg, rotationAngleDeg(cam_from_true_world.rotation, f.camera.cam_from_world->rotation));
    for (size_t i = 0; i < f.gt.size(); ++i) {
      const GtInstance& e = exported_gt.at(f.im_id)[i];
      ASSERT_EQ(e.obj_id, f.gt[i].obj_id);
      const ModelInfo& info = dataset->modelsInfo().at(e.obj_id);
      const auto points = eval::evaluationPoints(*dataset->model(e.obj_id), 500);
      worst_export_add_pct = std::max(worst_export_add_pct,
                                      100.0 * eval::poseError(points, info.isSymmetric(), e.cam_from_model, f.gt[i].cam_from_model) / info.diameter);
      worst_visib_fract = std::max(worst_visib_fract, std::abs(exported_info.at(f.im_id)[i].visib_fract - f.gt_info[i].visib_fract));
      const cv::Mat mine = readMaskImage(bop::SceneLayout{out}.maskVisib(f.im_id, static_cast<int>(i)));
      const cv::Mat truth = readMaskImage(scene->layout.maskVisib(f.im_id, static_cast<int>(i)));
      const int uni = cv::countNonZero(mine | truth);
      if (uni > 0) worst_mask_iou = std::min(worst_mask_iou, cv::countNonZero(mine & truth) / double(uni));
    }
  }
  EXPECT_LT(worst_export_add_pct, 2.0);
  EXPECT_LT(worst_export_t, 2.0);
  EXPECT_LT(worst_export_deg, 0.3);
  EXPECT_LT(worst_visib_fract, 0.05);
  EXPECT_GT(worst_mask_iou, 0.85);

  // The project file round-trips the whole annotation exactly.
  saveProject(dir / "scene.lchf-annotation.json", project);
  EXPECT_EQ(loadProject(dir / "scene.lchf-annotation.json"), project);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double generation = std::chrono::duration<double>(generated - started).count();
  double mean_rmse_mm = 0.0, mean_rmse_px = 0.0;
  for (const auto& [im_id, r] : registration.frames) {
    mean_rmse_mm += r.rmse_mm / kFrames;
    mean_rmse_px += r.rmse_px / kFrames;
  }
  std::printf("[annotation e2e] %d frames, %zu instances, %zu keypoints, %d keypoint clicks (%d without depth), "
              "max %d shared per frame pair\n", kFrames, reference_gt.size(), project.keypoints.size(), keypoint_clicks,
              failed_lifts, max_shared);
  std::printf("[annotation e2e] lifted keypoints: rms error %.2f mm along the ray, %.2f mm across (per axis), "
              "%.2f mm along the ray with the depth gradient\n", std::sqrt(sq_along / lifted_count),
              std::sqrt(sq_across / lifted_count), std::sqrt(sq_corrected / lifted_count));
  std::printf("[annotation e2e] joint keypoint registration of all frames: %.0f ms\n", solve_ms);
  std::printf("[annotation e2e] keypoint registration: worst cam_t_w2c error %.3f mm, camera centre %.3f mm, "
              "rotation %.4f deg; mean frame residual %.3f mm, %.3f px\n", keypoint_errors.t_mm, keypoint_errors.centre_mm,
              keypoint_errors.deg, mean_rmse_mm, mean_rmse_px);
  std::printf("[annotation e2e] after dense ICP refinement (%.1f s): worst cam_t_w2c error %.3f mm, camera centre "
              "%.3f mm, rotation %.4f deg\n", dense_seconds, errors.t_mm, errors.centre_mm, errors.deg);
  for (size_t i = 0; i < add_icp_pct.size(); ++i) {
    std::printf("[annotation e2e] instance %zu (obj %d): ADD %.2f%% of diameter from 3 point pairs, %.2f%% after ICP\n", i,
                reference_gt[i].obj_id, add_initial_pct[i], add_icp_pct[i]);
  }
  std::printf("[annotation e2e] export: worst ADD %.2f%% of diameter, worst cam_t_w2c %.3f mm, %.4f deg, "
              "worst visib_fract difference %.4f, worst mask_visib IoU %.3f\n", worst_export_add_pct, worst_export_t,
              worst_export_deg, worst_visib_fract, worst_mask_iou);
  std::printf("[annotation e2e] user actions: %d (%d keypoint clicks, %zu point-pair picks, %zu buttons); "
              "%.1f s (generation %.1f s)\n", actions, keypoint_clicks, 6 * reference_gt.size(),
              static_cast<size_t>(actions - keypoint_clicks) - 6 * reference_gt.size(), seconds, generation);
}

}  // namespace
}  // namespace lchf::annotation
