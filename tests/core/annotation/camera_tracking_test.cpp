// Automatic camera tracking (annotation/camera_tracking.h) on generated 20-frame handheld
// sequences through the sensor model (noise, quantisation, dropouts, holes): every camera
// against the generator's truth, with no keypoint clicked (issue 19: within 2 mm / 0.3 deg).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <random>

#include "annotation/camera_tracking.h"
#include "annotation/pose_graph.h"
#include "dataset/dataset.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::annotation {
namespace {

constexpr int kFrames = 20;
constexpr int kReference = kFrames / 2;

struct Sequence {
  test::TempDir dir;
  std::vector<TrackingFrame> frames;
  std::vector<Rigid3d> true_cam_from_world;
};

// One generated sequence per seed, shared by the tests (generating takes seconds).
const Sequence& sequence(uint64_t seed) {
  static std::map<uint64_t, std::unique_ptr<Sequence>> made;
  std::unique_ptr<Sequence>& s = made[seed];
  if (s) return *s;
  s = std::make_unique<Sequence>();
  synth::SceneGeneratorOptions options;
  options.object_ids = {1, 2, 3, 4, 5};
  options.instances_per_object = 1;
  options.frames_per_scene = kFrames;
  options.seed = seed;
  synth::generateDataset(s->dir / "data", options);
  const auto dataset = Dataset::open(s->dir / "data");
  for (int im_id : dataset->scene(0)->imageIds()) {
    const Frame f = dataset->loadFrame(0, im_id);
    s->frames.push_back({im_id, f.colour, f.depth_mm, f.camera.intrinsics});
    s->true_cam_from_world.push_back(*f.camera.cam_from_world);
  }
  return *s;
}

struct Errors {
  double worst_mm = 0.0, worst_deg = 0.0;
};

// Each tracked camera against the truth, both in the reference camera's frame: the distance
// between the camera centres and the angle between the orientations.
Errors errorsOf(const TrackingResult& r, const std::vector<TrackingFrame>& frames, const std::vector<Rigid3d>& truth,
                int reference_index, const char* label) {
  Errors e;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto it = r.world_from_cam.find(frames[i].im_id);
    if (it == r.world_from_cam.end()) continue;
    const Rigid3d true_ref_from_cam = truth[reference_index] * truth[i].inverse();
    const Rigid3d diff = true_ref_from_cam.inverse() * it->second;
    const double mm = diff.translation.norm();
    const double deg = Eigen::AngleAxisd(diff.rotation).angle() * 180.0 / M_PI;
    e.worst_mm = std::max(e.worst_mm, mm), e.worst_deg = std::max(e.worst_deg, deg);
  }
  std::printf("[ tracking ] %s: %zu of %zu frames tracked, worst camera %.2f mm / %.3f deg\n", label, r.world_from_cam.size(),
              frames.size(), e.worst_mm, e.worst_deg);
  return e;
}

TEST(CameraTracking, EveryCameraOfAHandheldSequenceWithinTwoMillimetresAndAThirdOfADegree) {
  for (uint64_t seed : {7u, 8u}) {
    const Sequence& s = sequence(seed);
    const TrackingResult r = trackCameras(s.frames, kReference);
    EXPECT_EQ(r.failed(), 0) << "seed " << seed;
    EXPECT_EQ(r.world_from_cam.size(), s.frames.size());
    for (const auto& [im_id, f] : r.frames) {
      EXPECT_TRUE(f.tracked) << "frame " << im_id << ": " << f.failure;
      EXPECT_GT(f.agreement, 0.8) << "frame " << im_id;
    }
    const Errors e = errorsOf(r, s.frames, s.true_cam_from_world, kReference, seed == 7 ? "seed 7, every frame" : "seed 8, every frame");
    EXPECT_LT(e.worst_mm, 2.0) << "seed " << seed;
    EXPECT_LT(e.worst_deg, 0.3) << "seed " << seed;
  }
}

TEST(CameraTracking, StillWithinTheTargetsWithEveryThirdFrameDropped) {
  for (uint64_t seed : {7u, 8u}) {
    const Sequence& s = sequence(seed);
    std::vector<TrackingFrame> frames;
    std::vector<Rigid3d> truth;
    int reference_index = -1;
    for (size_t i = 0; i < s.frames.size(); ++i) {
      if (i % 3 == 2) continue;  // larger motion between the frames left
      if (s.frames[i].im_id == kReference) reference_index = static_cast<int>(frames.size());
      frames.push_back(s.frames[i]);
      truth.push_back(s.true_cam_from_world[i]);
    }
    ASSERT_GE(reference_index, 0);
    const TrackingResult r = trackCameras(frames, kReference);
    EXPECT_EQ(r.failed(), 0) << "seed " << seed;
    const Errors e = errorsOf(r, frames, truth, reference_index, seed == 7 ? "seed 7, every third frame dropped" : "seed 8, every third frame dropped");
    EXPECT_LT(e.worst_mm, 2.0) << "seed " << seed;
    EXPECT_LT(e.worst_deg, 0.3) << "seed " << seed;
  }
}

TEST(CameraTracking, AFrameWithABlankDepthIsReportedFailedNotPlacedAndTheOthersStillTrack) {
  const Sequence& s = sequence(7);
  std::vector<TrackingFrame> frames = s.frames;
  const int blank = 14;
  frames[blank].depth_mm = cv::Mat::zeros(frames[blank].depth_mm.size(), CV_32F);
  const TrackingResult r = trackCameras(frames, kReference);
  EXPECT_EQ(r.failed(), 1);
  EXPECT_FALSE(r.frames.at(blank).tracked);
  EXPECT_EQ(r.world_from_cam.count(blank), 0u);
  EXPECT_NE(r.frames.at(blank).failure.find("no depth"), std::string::npos) << r.frames.at(blank).failure;
  // The frame after it was aligned past the gap.
  EXPECT_TRUE(r.frames.at(blank + 1).tracked);
  EXPECT_EQ(r.frames.at(blank + 1).aligned_to, blank - 1);
  const Errors e = errorsOf(r, frames, s.true_cam_from_world, kReference, "seed 7, frame 14 without depth");
  EXPECT_LT(e.worst_mm, 2.0);
  EXPECT_LT(e.worst_deg, 0.3);
}

// A frame the tracking cannot align (a jump of 8 frames, and no texture: its colour image is
// blank, so no features and no photometric term) is reported failed; one keypoint clicked in it
// and in a tracked frame repairs it.
TEST(CameraTracking, AFrameItFailsOnIsReportedAndOneKeypointRepairsIt) {
  const Sequence& s = sequence(7);
  const std::vector<int> kept = {6, 7, 8, 9, 10, 11, 19};
  std::vector<TrackingFrame> frames;
  std::vector<Rigid3d> truth;
  for (int i : kept) frames.push_back(s.frames[i]), truth.push_back(s.true_cam_from_world[i]);
  frames.back().colour = cv::Mat(frames.back().colour.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  const TrackingResult failed = trackCameras(frames, kReference);
  EXPECT_EQ(failed.failed(), 1);
  EXPECT_FALSE(failed.frames.at(19).tracked);
  EXPECT_FALSE(failed.frames.at(19).failure.empty());
  EXPECT_EQ(failed.world_from_cam.count(19), 0u);

  // The keypoint: a scene point (the table's centre) clicked in frames 11 and 19, lifted.
  std::vector<KeypointSighting> clicked;
  for (int im_id : {11, 19}) {
    KeypointSighting k;
    k.keypoint_id = 1, k.im_id = im_id;
    k.point_in_cam = s.true_cam_from_world[im_id] * Eigen::Vector3d::Zero();
    clicked.push_back(k);
  }
  const TrackingResult repaired = trackCameras(frames, kReference, clicked);
  EXPECT_EQ(repaired.failed(), 0);
  EXPECT_TRUE(repaired.frames.at(19).tracked);
  EXPECT_TRUE(repaired.frames.at(19).from_keypoints);
  const Errors e = errorsOf(repaired, frames, truth, 4, "seed 7, frame 19 after 11 without texture, one keypoint");
  EXPECT_LT(e.worst_mm, 2.5);
  EXPECT_LT(e.worst_deg, 0.3);
}

// The weak case of the tracking (docs/annotation.md): two objects on a wide table, depth
// stored in whole millimetres; the table dominates every frame and the odometry lets the camera
// slide along it undetected (seed 13: 33 mm in tracking_bench). Keypoints clicked on the table
// join the pose graph jointly with the odometry and pull the cameras back, a third of the way:
// the odometry's edges are confident where they are biased, so the joint solve still weighs
// them against the clicks (the limit is in the notes of issue 19).
TEST(CameraTracking, KeypointsWhereTheDepthLetsTheCameraSlideJoinTheSolveAndPullItBack) {
  test::TempDir dir;
  synth::SceneGeneratorOptions options;
  options.object_ids = {1, 2};
  options.instances_per_object = 1;
  options.frames_per_scene = 8;
  options.seed = 13;
  synth::generateDataset(dir / "data", options);
  const auto dataset = Dataset::open(dir / "data");
  std::vector<TrackingFrame> frames;
  std::vector<Rigid3d> truth;
  for (int im_id : dataset->scene(0)->imageIds()) {
    const Frame f = dataset->loadFrame(0, im_id);
    cv::Mat units, mm;
    f.depth_mm.convertTo(units, CV_16U);  // a millimetre sensor
    units.convertTo(mm, CV_32F);
    frames.push_back({im_id, f.colour, mm, f.camera.intrinsics});
    truth.push_back(*f.camera.cam_from_world);
  }
  const int reference = frames.front().im_id;
  const Errors alone = errorsOf(trackCameras(frames, reference), frames, truth, 0, "seed 13, 8 frames, mm depth, no keypoint");

  // Four points of the table (a square of 240 mm about its centre), clicked in every frame that
  // shows them unoccluded; lifted with 1 mm of noise per axis.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<KeypointSighting> clicked;
  int clicks = 0;
  const std::vector<Eigen::Vector3d> table = {{-120, -120, 0}, {120, -120, 0}, {120, 120, 0}, {-120, 120, 0}};
  for (size_t k = 0; k < table.size(); ++k) {
    for (size_t i = 0; i < frames.size(); ++i) {
      const Eigen::Vector3d p = truth[i] * table[k];
      const Eigen::Vector2d uv = frames[i].intrinsics.project(p);
      const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
      if (p.z() < 100.0 || u < 15 || v < 15 || u >= frames[i].depth_mm.cols - 15 || v >= frames[i].depth_mm.rows - 15) continue;
      if (std::abs(frames[i].depth_mm.at<float>(v, u) - p.z()) > 12.0) continue;  // hidden by an object, or a hole
      KeypointSighting s;
      s.keypoint_id = static_cast<int>(k) + 1, s.im_id = frames[i].im_id;
      s.point_in_cam = p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      clicked.push_back(s);
      ++clicks;
    }
  }
  const TrackingResult joint = trackCameras(frames, reference, clicked);
  EXPECT_EQ(joint.failed(), 0);
  char label[96];
  std::snprintf(label, sizeof label, "seed 13, 8 frames, mm depth, %d keypoint clicks (4 table points)", clicks);
  const Errors e = errorsOf(joint, frames, truth, 0, label);
  EXPECT_LT(e.worst_mm, 0.8 * alone.worst_mm);
  EXPECT_LT(e.worst_deg, 0.8 * alone.worst_deg);
}

// Point pairs alone determine a pose; with a motion edge that disagrees, enough of them win.
TEST(PoseGraph, PointPairsSeenFromTwoCamerasDetermineTheirRelativePose) {
  const Rigid3d world_from_b(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized()).toRotationMatrix(), {80, -30, 15});
  // Spread wide: four points within 150 mm of each other at 750 mm leave the camera free to turn
  // about them by a degree, which moves its centre by 12 mm for 1.6 mm at the points.
  const std::vector<Eigen::Vector3d> world = {{-400, -300, 500}, {400, -300, 900}, {400, 300, 600}, {-400, 300, 1000}};
  std::vector<PointPairEdge> pairs;
  for (const Eigen::Vector3d& p : world) pairs.push_back({0, 1, p, world_from_b.inverse() * p, 2.0});
  pairs.push_back({0, 7, world[0], world[0], 2.0});  // names an unknown pose: ignored
  const PoseGraphResult r = optimisePoseGraph({{0, Rigid3d()}, {1, Rigid3d()}}, {}, 0, {}, pairs);
  const Rigid3d diff = world_from_b.inverse() * r.world_from_cam.at(1);
  EXPECT_LT(diff.translation.norm(), 1e-4);
  EXPECT_LT(Eigen::AngleAxisd(diff.rotation).angle(), 1e-6);
  ASSERT_EQ(r.point_pair_error_mm.size(), 5u);
  EXPECT_LT(r.point_pair_error_mm[0], 1e-4);
  EXPECT_EQ(r.point_pair_error_mm[4], -1.0);
  // A measured motion 30 mm off, against the four points: the points hold (Huber-weighted edge).
  const Rigid3d wrong(world_from_b.rotation, world_from_b.translation + Eigen::Vector3d(30, 0, 0));
  std::vector<PointPairEdge> many;
  for (int repeat = 0; repeat < 5; ++repeat) many.insert(many.end(), pairs.begin(), pairs.begin() + 4);
  const PoseGraphResult held = optimisePoseGraph({{0, Rigid3d()}, {1, wrong}}, {{0, 1, wrong, 1.0}}, 0, {}, many);
  EXPECT_LT((held.world_from_cam.at(1).translation - world_from_b.translation).norm(), 3.0);
}

TEST(CameraTracking, AReferenceOutsideTheFramesIsRefused) {
  const Sequence& s = sequence(7);
  EXPECT_THROW(trackCameras({s.frames[0], s.frames[1]}, 99), std::invalid_argument);
}

}  // namespace
}  // namespace lchf::annotation
