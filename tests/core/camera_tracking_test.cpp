// Automatic camera tracking (annotation/camera_tracking.h) on generated 20-frame handheld
// sequences through the sensor model (noise, quantisation, dropouts, holes): every camera
// against the generator's truth, with no keypoint clicked (issue 19: within 2 mm / 0.3 deg).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "annotation/camera_tracking.h"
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
  EXPECT_LT(e.worst_mm, 3.0);
  EXPECT_LT(e.worst_deg, 0.3);
}

TEST(CameraTracking, AReferenceOutsideTheFramesIsRefused) {
  const Sequence& s = sequence(7);
  EXPECT_THROW(trackCameras({s.frames[0], s.frames[1]}, 99), std::invalid_argument);
}

}  // namespace
}  // namespace lchf::annotation
