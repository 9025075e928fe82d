#include "annotation/sequence_registration.h"

#include <gtest/gtest.h>

#include <random>

#include "render/viewpoints.h"

namespace lchf::annotation {
namespace {

const Intrinsics kK{575.0, 575.0, 319.5, 239.5, 640, 480};

// Cameras on an arc looking at a cloud of world points; world = camera 0's frame is not
// assumed: the truth is expressed relative to the reference camera when checked.
struct Sequence {
  std::vector<Rigid3d> cam_from_world;
  std::vector<Eigen::Vector3d> points;
};

Sequence makeSequence(int frames, int points, uint64_t seed) {
  Sequence s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  for (int i = 0; i < points; ++i) s.points.emplace_back(u(rng), u(rng), 0.3 * u(rng));
  for (int f = 0; f < frames; ++f) {
    const double a = 0.15 * f;
    s.cam_from_world.push_back(lookAt(Eigen::Vector3d(700 * std::cos(a), 700 * std::sin(a), 500), Eigen::Vector3d::Zero()));
  }
  return s;
}

// Keypoint k is seen in frames k % frames .. + span (a band, so pairs share a few).
std::vector<KeypointSighting> sightingsOf(const Sequence& s, int span) {
  std::vector<KeypointSighting> out;
  const int frames = static_cast<int>(s.cam_from_world.size());
  for (size_t k = 0; k < s.points.size(); ++k) {
    for (int j = 0; j < span; ++j) {
      const int f = (static_cast<int>(k) + j) % frames;
      const Eigen::Vector3d p = s.cam_from_world[static_cast<size_t>(f)] * s.points[k];
      out.push_back({static_cast<int>(k), f, kK.project(p), p, Eigen::Vector2d::Zero(), 0.0});
    }
  }
  return out;
}

std::map<int, Intrinsics> intrinsicsFor(int frames) {
  std::map<int, Intrinsics> k;
  for (int f = 0; f < frames; ++f) k[f] = kK;
  return k;
}

TEST(SequenceRegistration, ExactSightingsGiveExactPosesRelativeToTheReference) {
  const Sequence s = makeSequence(8, 48, 3);
  const int reference = 3;
  const RegistrationResult r = registerSequence(sightingsOf(s, 4), intrinsicsFor(8), reference);
  ASSERT_TRUE(r.ok()) << r.failure;
  ASSERT_EQ(r.world_from_cam.size(), 8u);
  EXPECT_EQ(r.world_from_cam.at(reference).rotation, Eigen::Matrix3d::Identity());
  for (int f = 0; f < 8; ++f) {
    const Rigid3d truth = s.cam_from_world[reference] * s.cam_from_world[static_cast<size_t>(f)].inverse();
    EXPECT_LT((r.world_from_cam.at(f).translation - truth.translation).norm(), 1e-6) << f;
    EXPECT_LT(rotationAngleDeg(r.world_from_cam.at(f).rotation, truth.rotation), 1e-6) << f;
    EXPECT_FALSE(r.frames.at(f).badlyConstrained()) << r.frames.at(f).warnings.front();
    EXPECT_LT(r.frames.at(f).rmse_mm, 1e-6);
    EXPECT_LT(r.frames.at(f).rmse_px, 1e-6);
  }
  for (const auto& [id, k] : r.keypoints) {
    ASSERT_TRUE(k.point_in_world.has_value());
    EXPECT_LT((*k.point_in_world - s.cam_from_world[reference] * s.points[static_cast<size_t>(id)]).norm(), 1e-6);
  }
}

TEST(SequenceRegistration, JointSolutionDoesNotAccumulateAlongTheChain) {
  // Noisy sightings in a closed band: the far end is no worse than the middle.
  const Sequence s = makeSequence(12, 96, 4);
  std::vector<KeypointSighting> sightings = sightingsOf(s, 4);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& x : sightings) {
    x.point_in_cam += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    x.pixel = kK.project(x.point_in_cam);
  }
  const RegistrationResult r = registerSequence(sightings, intrinsicsFor(12), 0);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.world_from_cam.size(), 12u);
  double worst = 0.0;
  for (int f = 0; f < 12; ++f) {
    const Rigid3d truth = s.cam_from_world[0] * s.cam_from_world[static_cast<size_t>(f)].inverse();
    worst = std::max(worst, rotationAngleDeg(r.world_from_cam.at(f).rotation, truth.rotation));
  }
  EXPECT_LT(worst, 0.5);
}

TEST(SequenceRegistration, OutliersAndWeakFramesAreFlagged) {
  const Sequence s = makeSequence(6, 36, 6);
  std::vector<KeypointSighting> sightings = sightingsOf(s, 4);
  sightings[5].point_in_cam += Eigen::Vector3d(40, 0, 0);  // a wrong click
  const int wrong_frame = sightings[5].im_id, wrong_keypoint = sightings[5].keypoint_id;
  // Frame 6 shares only two keypoints with the rest; frame 7 none at all.
  for (int k : {0, 1}) {
    const Eigen::Vector3d p = s.cam_from_world[2] * s.points[static_cast<size_t>(k)];
    sightings.push_back({k, 6, kK.project(p), p, Eigen::Vector2d::Zero(), 0.0});
  }
  std::map<int, Intrinsics> k = intrinsicsFor(8);
  const RegistrationResult r = registerSequence(sightings, k, 0);
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_FALSE(r.frames.at(6).registered);
  EXPECT_TRUE(r.frames.at(6).badlyConstrained());
  EXPECT_FALSE(r.frames.at(7).registered);
  EXPECT_NE(r.frames.at(7).warnings.front().find("no keypoints"), std::string::npos);
  bool found = false;
  for (const SightingResidual& x : r.sightings) {
    if (x.im_id == wrong_frame && x.keypoint_id == wrong_keypoint) {
      found = true;
      EXPECT_FALSE(x.inlier);
      EXPECT_GT(x.residual_mm, 20.0);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(r.frames.at(wrong_frame).badlyConstrained());
  for (int f = 0; f < 6; ++f) {
    const Rigid3d truth = s.cam_from_world[0] * s.cam_from_world[static_cast<size_t>(f)].inverse();
    EXPECT_LT((r.world_from_cam.at(f).translation - truth.translation).norm(), 1e-5) << f;
  }
}

TEST(SequenceRegistration, BadInputIsReportedNotThrown) {
  const Sequence s = makeSequence(3, 12, 7);
  std::vector<KeypointSighting> sightings = sightingsOf(s, 3);
  EXPECT_NE(registerSequence(sightings, intrinsicsFor(3), 9).failure.find("reference"), std::string::npos);
  EXPECT_NE(registerSequence(sightings, intrinsicsFor(2), 0).failure.find("no intrinsics"), std::string::npos);
  sightings.push_back(sightings.front());
  EXPECT_NE(registerSequence(sightings, intrinsicsFor(3), 0).failure.find("twice"), std::string::npos);
  sightings.pop_back();
  sightings[2].point_in_cam.z() = -5.0;
  EXPECT_FALSE(registerSequence(sightings, intrinsicsFor(3), 0).ok());
}

}  // namespace
}  // namespace lchf::annotation
