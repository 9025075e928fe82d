// Instance proposals (proposals/): symmetric poses, clustering of world-frame detections, and
// the judging of clusters on a generated scene's real depth (support, fit, overlaps, instances
// already annotated), then the project edits that accept and reject proposals.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "annotation/project.h"
#include "dataset/dataset.h"
#include "lchf/detect_frame.h"
#include "lchf/detector_presets.h"
#include "proposals/detection_clustering.h"
#include "proposals/instance_proposals.h"
#include "proposals/symmetric_pose.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::proposals {
namespace {

Eigen::Matrix3d turn(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

ModelInfo box(double diameter) {
  ModelInfo info;
  info.diameter = diameter;
  info.min = Eigen::Vector3d(-30, -20, -40);
  info.size = Eigen::Vector3d(60, 40, 80);
  return info;
}

TEST(SymmetricPose, DiscreteAndContinuousEquivalentsAreFoundAndOthersAreNot) {
  const Rigid3d reference(turn(40, {1, 2, 3}), {10, 20, 300});
  ModelInfo plain = box(100);
  ModelInfo flip = plain;
  flip.symmetries_discrete.push_back(Rigid3d(turn(180, Eigen::Vector3d::UnitZ()), Eigen::Vector3d::Zero()));
  ModelInfo revolution = plain;
  revolution.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  const Rigid3d flipped(reference.rotation * turn(180, Eigen::Vector3d::UnitZ()), reference.translation);
  const Rigid3d spun(reference.rotation * turn(73, Eigen::Vector3d::UnitZ()), reference.translation);
  const Rigid3d tilted(reference.rotation * turn(73, Eigen::Vector3d::UnitZ()) * turn(9, Eigen::Vector3d::UnitX()),
                       reference.translation);
  EXPECT_NEAR(symmetricRotationDistanceDeg(reference, flipped, plain), 180.0, 1e-6);
  EXPECT_NEAR(symmetricRotationDistanceDeg(reference, flipped, flip), 0.0, 1e-6);
  EXPECT_NEAR(symmetricRotationDistanceDeg(reference, spun, flip), 73.0, 1e-6);
  EXPECT_NEAR(symmetricRotationDistanceDeg(reference, spun, revolution), 0.0, 1e-5);
  // A tilt of the axis is no symmetry: what is left is the tilt.
  EXPECT_NEAR(symmetricRotationDistanceDeg(reference, tilted, revolution), 9.0, 1e-5);
  // The equivalent keeps the object where it is (the axis runs through the box centre here).
  EXPECT_LT((centreOf(closestSymmetricPose(reference, spun, revolution), revolution) - centreOf(spun, revolution)).norm(), 1e-9);
}

TEST(DetectionClustering, DetectionsOfOneInstanceFromManyFramesBecomeOneClusterAtTheirMean) {
  ModelsInfo infos{{1, box(100)}, {2, box(120)}};
  infos[2].symmetries_discrete.push_back(Rigid3d(turn(180, Eigen::Vector3d::UnitZ()), Eigen::Vector3d::Zero()));
  const Rigid3d a(turn(20, {0, 0, 1}), {0, 0, 0});
  const Rigid3d b(turn(-50, {1, 0, 1}), {70, 10, 0});    // object 1 again, 70 mm away: another instance
  const Rigid3d c(turn(110, {0, 1, 1}), {-60, 90, 20});  // object 2, symmetric
  std::mt19937_64 rng(5);
  std::normal_distribution<double> mm(0.0, 2.0), deg(0.0, 2.0);
  auto noisy = [&](const Rigid3d& p) {
    return Rigid3d(p.rotation * turn(deg(rng), {mm(rng), mm(rng), mm(rng)}), p.translation + Eigen::Vector3d(mm(rng), mm(rng), mm(rng)));
  };
  std::vector<WorldDetection> detections;
  for (int im_id = 0; im_id < 6; ++im_id) {
    detections.push_back({im_id, 1, noisy(a), 0.1});
    detections.push_back({im_id, 1, noisy(b), 0.08});
    // Every other frame the detector reports the flipped equivalent of object 2.
    Rigid3d seen = noisy(c);
    if (im_id % 2 == 1) seen.rotation = seen.rotation * turn(180, Eigen::Vector3d::UnitZ());
    detections.push_back({im_id, 2, seen, 0.05});
  }
  detections.push_back({3, 1, noisy(a), 0.02});  // a second, weaker detection of `a` in frame 3
  detections.push_back({4, 2, Rigid3d(turn(-70, {1, 0, 0}), {300, 0, 0}), 0.3});  // a lone false one
  const std::vector<DetectionCluster> clusters = clusterDetections(detections, infos);
  ASSERT_EQ(clusters.size(), 5u);  // a, b, c, the lone one, and frame 3's second detection of a
  int full = 0;
  for (const DetectionCluster& cl : clusters) {
    std::set<int> frames;
    for (int m : cl.members) frames.insert(detections[m].im_id);
    EXPECT_EQ(frames.size(), cl.members.size()) << "one detection per frame";
    if (cl.members.size() != 6) continue;
    ++full;
    const Rigid3d& truth = cl.obj_id == 2 ? c : ((cl.world_from_model.translation - a.translation).norm() < 20 ? a : b);
    EXPECT_LT((cl.world_from_model.translation - truth.translation).norm(), 3.0);
    EXPECT_LT(symmetricRotationDistanceDeg(truth, cl.world_from_model, infos.at(cl.obj_id)), 3.0);
  }
  EXPECT_EQ(full, 3);
}

// A generated 6-frame sequence with three objects, loaded once.
struct Scene {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  std::vector<annotation::RegisteredDepth> views;
  annotation::AnnotationProject project;
  std::vector<GtInstance> world_gt;  // cam_from_model of the truth in the world (first camera)
};
Scene& generated() {
  static Scene s = [] {
    Scene scene;
    synth::SceneGeneratorOptions options;
    options.object_ids = {1, 2, 3};
    options.instances_per_object = 1;
    options.frames_per_scene = 6;
    options.seed = 4;
    synth::generateDataset(scene.dir / "data", options);
    scene.dataset = Dataset::open(scene.dir / "data");
    const std::vector<int> ids = scene.dataset->scene(0)->imageIds();
    const Frame first = scene.dataset->loadFrame(0, ids.front());
    for (int im_id : ids) {
      const Frame f = scene.dataset->loadFrame(0, im_id);
      const Rigid3d world_from_cam = *first.camera.cam_from_world * f.camera.cam_from_world->inverse();
      scene.views.push_back({im_id, f.depth_mm, f.camera.intrinsics, world_from_cam});
      scene.project.cameras[im_id] = {world_from_cam, annotation::Provenance::kTracked, "t"};
    }
    for (const GtInstance& g : first.gt) scene.world_gt.push_back(g);
    return scene;
  }();
  return s;
}

TEST(InstanceProposals, ClustersAreJudgedBySupportFitOverlapAndWhatIsAnnotatedAlready) {
  Scene& s = generated();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> mm(0.0, 1.5);
  std::vector<WorldDetection> detections;
  for (const annotation::RegisteredDepth& v : s.views) {
    for (const GtInstance& g : s.world_gt) {
      Rigid3d p = g.cam_from_model;
      p.translation += Eigen::Vector3d(mm(rng), mm(rng), mm(rng));
      detections.push_back({v.im_id, g.obj_id, p, 0.1});
    }
  }
  const GtInstance& first = s.world_gt[0];
  // Object 1 turned half about its upright axis, in three frames: a cluster of its own (the
  // cup has no symmetry) that overlaps the better-supported true one.
  Rigid3d turned = first.cam_from_model;
  turned.rotation = turned.rotation * turn(180, Eigen::Vector3d::UnitZ());
  for (int i = 0; i < 3; ++i) detections.push_back({s.views[i].im_id, 1, turned, 0.05});
  // Object 3 floating 150 mm towards the first camera in every frame: consistent, but the depth
  // sees through it.
  Rigid3d floating = s.world_gt[2].cam_from_model;
  floating.translation.z() -= 150.0;
  floating.translation.x() += 250.0;
  for (const auto& v : s.views) detections.push_back({v.im_id, 3, floating, 0.2});
  // Object 1 in one frame only, far away.
  Rigid3d lone = first.cam_from_model;
  lone.translation.x() -= 300.0;
  detections.push_back({s.views[2].im_id, 1, lone, 0.5});

  const ProposalRun run = proposalsFromDetections(detections, s.views, *s.dataset, s.project, {});
  ASSERT_EQ(run.proposals.size(), 3u);
  for (const annotation::InstanceProposal& p : run.proposals) {
    EXPECT_EQ(p.support.size(), 6u);
    EXPECT_GT(p.fit, 0.8);
    bool matched = false;
    for (const GtInstance& g : s.world_gt) {
      matched |= g.obj_id == p.obj_id && (g.cam_from_model.translation - p.world_from_model.translation).norm() < 3.0;
    }
    EXPECT_TRUE(matched) << "object " << p.obj_id;
  }
  EXPECT_EQ(run.duplicates, 1);
  EXPECT_EQ(run.poor_fit, 1);
  EXPECT_EQ(run.too_little_support, 1);

  // An instance already placed there: no proposal for it.
  annotation::AnnotationProject placed = s.project;
  placed.instances[1] = {first.obj_id, first.cam_from_model, annotation::Provenance::kManual, "t"};
  const ProposalRun again = proposalsFromDetections(detections, s.views, *s.dataset, placed, {});
  EXPECT_EQ(again.proposals.size(), 2u);
  EXPECT_EQ(again.already_annotated, 2);  // the true one and its turned duplicate
  EXPECT_EQ(again.duplicates, 0);
}

TEST(InstanceProposals, FramesAreSpreadEvenlyAndOptionsAreValidated) {
  annotation::AnnotationProject p;
  for (int im_id = 0; im_id < 20; ++im_id) p.cameras[im_id] = {};
  EXPECT_EQ(proposalFrames(p, 5), (std::vector<int>{0, 5, 10, 14, 19}));
  EXPECT_EQ(proposalFrames(p, 0).size(), 20u);
  EXPECT_EQ(proposalFrames(p, 30).size(), 20u);
  ProposalOptions o;
  EXPECT_EQ(o.validate(), "");
  o.min_fit = 1.5;
  EXPECT_NE(o.validate().find("min_fit"), std::string::npos);
  o = {};
  o.cluster.rotation_deg = 0;
  EXPECT_NE(o.validate().find("cluster.rotation_deg"), std::string::npos);
  EXPECT_THROW(proposeInstances(*generated().dataset, annotation::AnnotationProject{}, {}, {}, o), std::invalid_argument);
}

// Cancels at the `n`-th report: the run stops there with Cancelled.
class CancelAt : public ProgressSink {
 public:
  explicit CancelAt(int n) : n_(n) {}
  void report(const std::string&, long, long) override { ++reports_; }
  bool cancelled() const override { return reports_ >= n_; }

 private:
  int n_;
  int reports_ = 0;
};

TEST(InstanceProposals, ARunCanBeCancelledBeforeAndBetweenFrames) {
  Scene& s = generated();
  const auto forest = std::make_shared<const detector::Forest>(test::smallForest(*s.dataset->model(1), 1));
  detector::DetectorOptions fast = detector::detectorPreset("paper");  // votes only: the frames go quickly
  fast.latent.iterations = 0;
  const auto objects = detector::prepareDetectorModels({forest}, [&](int id) { return s.dataset->model(id); }, fast);
  CancelAt at_once(1), after_one(2);
  EXPECT_THROW(proposeInstances(*s.dataset, s.project, objects, fast, {}, &at_once), Cancelled);
  EXPECT_THROW(proposeInstances(*s.dataset, s.project, objects, fast, {}, &after_one), Cancelled);
  CancelAt never(1 << 30);
  const ProposalRun run = proposeInstances(*s.dataset, s.project, objects, fast, {}, &never);
  EXPECT_EQ(run.frames.size(), 6u);
}

TEST(InstanceProposals, AcceptingMakesInstancesWithProvenanceProposedAndRejectingDropsThem) {
  annotation::AnnotationProject p;
  p.instances[4] = {1, Rigid3d(), annotation::Provenance::kManual, "t"};
  annotation::InstanceProposal a, b, c;
  a.obj_id = 2;
  a.world_from_model.translation = {1, 2, 3};
  b.obj_id = 3;
  c.obj_id = 5;
  setProposals(&p, {a, b, c});
  ASSERT_EQ(p.proposals.size(), 3u);
  EXPECT_EQ(acceptProposal(&p, 1, "now"), 5);
  EXPECT_EQ(p.instances.at(5).obj_id, 2);
  EXPECT_EQ(p.instances.at(5).provenance, annotation::Provenance::kProposed);
  EXPECT_EQ(p.instances.at(5).world_from_model.translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(acceptProposal(&p, 1, "now"), 0);  // gone
  EXPECT_TRUE(rejectProposal(&p, 2));
  EXPECT_FALSE(rejectProposal(&p, 2));
  EXPECT_EQ(acceptAllProposals(&p, "now"), 1);
  EXPECT_TRUE(p.proposals.empty());
  EXPECT_EQ(p.instances.at(6).obj_id, 5);
  // A new run replaces what is pending.
  setProposals(&p, {a});
  setProposals(&p, {b, c});
  EXPECT_EQ(p.proposals.size(), 2u);
  EXPECT_EQ(p.proposals.begin()->second.obj_id, 3);
}

}  // namespace
}  // namespace lchf::proposals
