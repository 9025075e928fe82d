#include "lchf/placed_agreement.h"

#include <gtest/gtest.h>

#include <random>

#include "render/rasterizer.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf::detector::detail {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

// A cup in front of a wall with a hole (no depth there) and a noisy colour: every branch of
// the score (on the surface, behind, occluded, unmeasured, outside the image) is reached.
Modalities testScene() {
  const ObjectModel cup = synth::bundledObject(1).model;
  const ObjectModel wall = test::makeBox(2000, 2000, 10);
  RenderOptions options;
  options.want_colour = true;
  const RenderResult r = render(kCamera,
                                {{&cup, test::poseAt(cup, test::awkwardRotation(), {40, 30, 750})},
                                 {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 900})}},
                                options);
  Modalities m;
  m.depth_mm = r.depth_mm.clone();
  m.depth_mm(cv::Rect(300, 200, 60, 40)).setTo(0.0f);
  m.colour = r.colour.clone();
  cv::Mat noise(m.colour.size(), CV_8UC3);
  cv::randu(noise, 0, 40);
  m.colour += noise;
  return m;
}

PlacedPoints placed(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& chroma,
                    const std::vector<Eigen::Vector3f>& ring, size_t ring_count) {
  PlacedPoints p;
  p.resize(points.size(), ring_count);
  for (size_t i = 0; i < points.size(); ++i) p.setPoint(i, points[i], chroma[i]);
  for (size_t i = 0; i < ring_count; ++i) p.setRing(i, ring[i]);
  return p;
}

}  // namespace

TEST(PlacedAgreement, TheSimdPathGivesTheScalarPathsScoresBitForBit) {
  const Modalities scene = testScene();
  Modalities grey = scene;
  grey.colour.release();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> spread(-120.0f, 120.0f), unit(0.0f, 1.0f);
  for (const Modalities* m : {&scene, static_cast<const Modalities*>(&grey)}) {
    const PoseSearchImage image(*m);
    for (int trial = 0; trial < 300; ++trial) {
      const size_t count = 1 + trial % 45, ring = trial % 13;
      std::vector<Eigen::Vector3f> points, chroma, rim;
      for (size_t i = 0; i < count; ++i) points.emplace_back(spread(rng), spread(rng), spread(rng));
      for (size_t i = 0; i < count; ++i) chroma.emplace_back(0.3f * unit(rng), 0.3f * unit(rng), 0.3f * unit(rng));
      for (size_t i = 0; i < ring; ++i) rim.emplace_back(spread(rng), spread(rng), spread(rng));
      // Centres in front of, on and behind the scene, some far off the image.
      const Eigen::Vector3f centre(spread(rng) * (trial % 7 == 0 ? 20.0f : 1.0f), spread(rng), 600.0f + 3.0f * spread(rng));
      const float tolerance = 5.0f + 30.0f * unit(rng);
      const double beat = trial % 3 == 0 ? -2.0 : 0.5 * unit(rng);
      const PlacedPoints p = placed(points, chroma, rim, ring);
      const double simd = placedAgreement(p, centre, image, kCamera, tolerance, beat, true);
      const double scalar = placedAgreement(p, centre, image, kCamera, tolerance, beat, false);
      ASSERT_EQ(simd, scalar) << "trial " << trial;
    }
  }
}

TEST(PlacedAgreement, PointsOnTheMeasuredSurfaceScoreOneAndPointsSeenThroughMinusOne) {
  Modalities flat;
  flat.depth_mm = cv::Mat(480, 640, CV_32F, cv::Scalar(800.0f));
  const PoseSearchImage image(flat);
  const std::vector<Eigen::Vector3f> on(10, Eigen::Vector3f(0, 0, 0)), chroma(10, Eigen::Vector3f::Zero());
  const PlacedPoints bare = placed(on, chroma, {}, 0), ringed = placed(on, chroma, on, 4);
  for (bool simd : {true, false}) {
    EXPECT_EQ(placedAgreement(bare, {0, 0, 800}, image, kCamera, 10.0f, -2.0, simd), 1.0);
    EXPECT_EQ(placedAgreement(bare, {0, 0, 700}, image, kCamera, 10.0f, -2.0, simd), -1.0);
    // In front of the surface by more than the tolerance: occluded, nothing either way.
    EXPECT_EQ(placedAgreement(bare, {0, 0, 900}, image, kCamera, 10.0f, -2.0, simd), 0.0);
    // A ring on the surface counts against (0.5 each, per surface point).
    EXPECT_NEAR(placedAgreement(ringed, {0, 0, 800}, image, kCamera, 10.0f, -2.0, simd), 0.8, 1e-6);
  }
}

}  // namespace lchf::detector::detail
