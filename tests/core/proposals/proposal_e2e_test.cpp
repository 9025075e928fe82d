// The scripted annotation of issue 19: a recording of the generated 5-instance handheld
// sequence (paired colour/depth folders and a calibration file, as a sensor leaves them)
// annotated the way a user would in the studio with the detector's help, every action counted:
//   import the recording into a dataset holding the objects' models; Track Cameras (no keypoint
//   clicked); load the forests (trained by the project beforehand, not counted as annotation);
//   Propose Instances; Accept All; each instance selected and refined by ICP on the fused cloud;
//   export. The same flow clicked through in the real window: tests/widgets/annotate_recording_test.cpp. The exported BOP scene is compared with the generator's truth in every frame.
// 291 actions did this by hand (tests/core/annotation/annotation_e2e_test.cpp, issue 7).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <set>

#include "annotation/bop_export.h"
#include "annotation/fused_cloud.h"
#include "annotation/instance_placement.h"
#include "annotation/project.h"
#include "annotation/project_registration.h"
#include "dataset/bop_json.h"
#include "dataset/dataset.h"
#include "eval/pose_error.h"
#include "lchf/detect_frame.h"
#include "lchf/train_object.h"
#include "proposals/instance_proposals.h"
#include "recording/recording_import.h"
#include "recording_writer.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::proposals {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Forests as a user trains them for annotation work: 4 trees from level-1 views, a few
// background frames (about 3 s per object here).
std::vector<std::shared_ptr<const detector::Forest>> trainForests(const Dataset& dataset, const std::vector<int>& obj_ids,
                                                                   const Intrinsics& camera) {
  std::vector<std::shared_ptr<const detector::Forest>> forests;
  for (int obj_id : obj_ids) {
    forests.push_back(std::make_shared<detector::Forest>(test::annotationForest(*dataset.model(obj_id), obj_id, camera)));
  }
  return forests;
}

TEST(ProposalEndToEnd, ARecordingAnnotatedWithTheDetectorsProposalsInFewActionsMatchesTheTruth) {
  const auto started = Clock::now();
  test::TempDir dir;
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2, 3, 4, 5};
  scene.instances_per_object = 1;
  scene.frames_per_scene = 20;
  scene.seed = 7;
  synth::generateDataset(dir / "truth", scene);
  const auto truth = Dataset::open(dir / "truth");
  const test::WrittenRecording recording = test::writePairedRecording(*truth, 0, dir / "recording");
  // The user's dataset: the objects' models (what the forests were trained from), no scene yet.
  fs::create_directories(dir / "mine");
  fs::copy(dir / "truth" / "models", dir / "mine" / "models");
  const auto trained = Clock::now();
  const auto forests = trainForests(*truth, scene.object_ids, recording.intrinsics);
  const double train_seconds = secondsSince(trained);
  int actions = 0;

  // Import: File > Import Recording..., the recording folder, the dataset, the calibration, OK.
  actions += 5;
  const auto import_started = Clock::now();
  recording::ImportOptions import;
  import.dataset = dir / "mine";
  import.calibration = recording.calibration;
  const recording::ImportSummary imported = recording::importRecording(recording::listRecording({recording.dir}), import);
  const double import_seconds = secondsSince(import_started);
  ASSERT_EQ(imported.frames, 20);
  const auto dataset = Dataset::open(dir / "mine");
  const std::vector<int> ids = dataset->scene(imported.scene_id)->imageIds();

  // Track Cameras (a fresh project in the studio: the first frame is the reference).
  ++actions;
  const auto track_started = Clock::now();
  annotation::AnnotationProject project;
  project.dataset_root = dataset->root();
  project.scene_id = imported.scene_id;
  project.reference_im_id = ids.front();
  const annotation::TrackingResult tracking =
      annotation::trackCameras(annotation::trackingFramesOf(*dataset, imported.scene_id), project.reference_im_id, {});
  annotation::applyTracking(&project, tracking, annotation::timestampNow());
  const double track_seconds = secondsSince(track_started);
  ASSERT_EQ(project.cameras.size(), ids.size());
  const Rigid3d true_reference_from_world = recording.true_cam_from_world.front();
  double worst_camera_mm = 0.0, worst_camera_deg = 0.0;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Rigid3d estimate = project.cameras.at(ids[i]).world_from_cam.inverse() * true_reference_from_world;
    worst_camera_mm = std::max(worst_camera_mm, (estimate.translation - recording.true_cam_from_world[i].translation).norm());
    worst_camera_deg = std::max(worst_camera_deg, rotationAngleDeg(estimate.rotation, recording.true_cam_from_world[i].rotation));
  }
  EXPECT_LT(worst_camera_mm, 2.0);
  EXPECT_LT(worst_camera_deg, 0.3);

  // Load the forests (one file dialog, the five files), then the Proposals tab and Propose
  // Instances.
  actions += 2;
  actions += 2;
  const auto propose_started = Clock::now();
  const detector::DetectorOptions detector;  // the default: the accurate preset
  const auto objects = detector::prepareDetectorModels(
      forests, [&](int obj_id) { return dataset->model(obj_id); }, detector);
  const ProposalRun run = proposeInstances(*dataset, project, objects, detector);
  const double propose_seconds = secondsSince(propose_started);
  std::multiset<int> proposed_objects;
  for (const auto& p : run.proposals) proposed_objects.insert(p.obj_id);
  EXPECT_EQ(proposed_objects, std::multiset<int>(scene.object_ids.begin(), scene.object_ids.end()))
      << "one proposal per instance, none false";
  for (const auto& f : run.frames) EXPECT_TRUE(f.failure.empty()) << "frame " << f.im_id << ": " << f.failure;
  setProposals(&project, run.proposals);

  // The proposals against the truth, before anything else.
  const Frame reference_truth = truth->loadFrame(0, ids.front());
  auto errorPct = [&](int obj_id, const Rigid3d& world_from_model) {
    for (const GtInstance& g : reference_truth.gt) {
      if (g.obj_id != obj_id) continue;
      const ModelInfo& info = dataset->modelsInfo().at(obj_id);
      const Rigid3d reference_from_world = project.cameras.at(ids.front()).world_from_cam.inverse();
      return 100.0 * eval::poseError(eval::evaluationPoints(*dataset->model(obj_id)), info.isSymmetric(),
                                     reference_from_world * world_from_model, g.cam_from_model) / info.diameter;
    }
    return 1e9;
  };
  std::map<int, double> proposal_pct;
  for (const auto& [id, p] : project.proposals) proposal_pct[p.obj_id] = errorPct(p.obj_id, p.world_from_model);

  // Accept All, then the Instances tab and each instance selected and refined by ICP on the
  // fused cloud.
  actions += 2;
  ASSERT_EQ(acceptAllProposals(&project, annotation::timestampNow()), 5);
  const auto icp_started = Clock::now();
  std::vector<annotation::RegisteredDepth> views;
  for (int im_id : ids) {
    const Frame f = dataset->loadFrame(imported.scene_id, im_id);
    views.push_back({im_id, f.depth_mm, f.camera.intrinsics, project.cameras.at(im_id).world_from_cam});
  }
  const annotation::OrientedCloud fused = annotation::fuseRegisteredOrientedClouds(views, 2);
  std::map<int, double> icp_pct;
  for (auto& [id, instance] : project.instances) {
    EXPECT_EQ(instance.provenance, annotation::Provenance::kProposed);
    actions += 2;  // select it, "ICP (fused cloud)"
    const annotation::InstanceFit fit = annotation::refineInstanceWithIcp(*dataset->model(instance.obj_id),
                                                                          instance.world_from_model, fused, views);
    ASSERT_TRUE(fit.ok()) << fit.failure;
    instance.world_from_model = fit.world_from_model;
    instance.provenance = annotation::Provenance::kIcp;
    icp_pct[instance.obj_id] = errorPct(instance.obj_id, instance.world_from_model);
    EXPECT_LT(icp_pct[instance.obj_id], 2.0) << "object " << instance.obj_id;
  }
  const double icp_seconds = secondsSince(icp_started);

  // Export (the button, the folder) and compare with the truth in every frame.
  actions += 2;
  const auto out = dir / "export" / "000000";
  const annotation::ExportSummary summary = annotation::exportBopScene(project, *dataset, out);
  EXPECT_EQ(summary.frames, 20);
  const SceneGt exported = bop::readSceneGt(out / "scene_gt.json");
  double worst_export_pct = 0.0;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Frame f = truth->loadFrame(0, ids[i]);
    ASSERT_EQ(exported.at(ids[i]).size(), f.gt.size());
    for (const GtInstance& g : f.gt) {
      double best = 1e9;  // the exported instance of the same object
      for (const GtInstance& e : exported.at(ids[i])) {
        if (e.obj_id != g.obj_id) continue;
        const ModelInfo& info = dataset->modelsInfo().at(g.obj_id);
        best = std::min(best, 100.0 * eval::poseError(eval::evaluationPoints(*dataset->model(g.obj_id), 500), info.isSymmetric(),
                                                      e.cam_from_model, g.cam_from_model) / info.diameter);
      }
      worst_export_pct = std::max(worst_export_pct, best);
    }
  }
  EXPECT_LT(worst_export_pct, 2.0);
  EXPECT_LE(actions, 30);

  std::printf("[proposal e2e] training 5 forests %.1f s (not counted); import %.1f s; tracking %.1f s, worst camera "
              "%.3f mm / %.4f deg; proposals %.1f s (%zu frames, detection %.1f s), ICP %.1f s; whole test %.1f s\n",
              train_seconds, import_seconds, track_seconds, worst_camera_mm, worst_camera_deg, propose_seconds,
              run.frames.size(), run.detect_seconds, icp_seconds, secondsSince(started));
  std::printf("[proposal e2e] %d valid detections, %d clusters, %zu proposals; left out: %d too little support, %d poor "
              "fit, %d overlapping\n", run.detections, run.clusters, run.proposals.size(), run.too_little_support,
              run.poor_fit, run.duplicates);
  for (const auto& p : run.proposals) {
    std::printf("[proposal e2e] object %d: support %zu of %d frames, fit %.3f; ADD %.2f%% of the diameter as proposed, "
                "%.2f%% after ICP\n", p.obj_id, p.support.size(), p.frames_in_view, p.fit, proposal_pct[p.obj_id],
                icp_pct[p.obj_id]);
  }
  std::printf("[proposal e2e] export: worst ADD %.2f%% of the diameter over 20 frames; %d user actions (the manual flow: "
              "291)\n", worst_export_pct, actions);
}

}  // namespace
}  // namespace lchf::proposals
