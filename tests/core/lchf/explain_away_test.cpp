// Explaining away (DetectorOptions::explain_away.explain_away_passes): the pixels a hypothesis explains, and
// the detector finding both of two instances side by side, closer than its suppression disc.
#include <gtest/gtest.h>

#include "eval/pose_error.h"
#include "lchf/detector.h"
#include "lchf/modalities.h"
#include "lchf/verification.h"
#include "render/rasterizer.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

using test::awkwardRotation;
using test::poseAt;

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

Modalities frameOf(const std::vector<RenderInstance>& instances) {
  RenderOptions options;
  options.want_colour = true;
  const RenderResult r = render(kCamera, instances, options);
  return computeModalities(r.colour, r.depth_mm, kCamera);
}

}  // namespace

// A box rendered alone explains every pixel it covers; measured 30 mm behind (beyond the
// 15 mm tolerance) none; the second marking of the same pose finds them all marked already.
TEST(ExplainedPixels, MarksThePixelsWhoseDepthAgreesAndCountsThoseMarkedBefore) {
  const ObjectModel box = test::makeBox(80, 60, 40);
  const Rigid3d pose = poseAt(box, awkwardRotation(), {10, -20, 600});
  const RenderResult alone = render(kCamera, {{&box, pose}}, RenderOptions{});
  const int covered = cv::countNonZero(alone.depth_mm > 0.0f);
  ASSERT_GT(covered, 1000);
  RenderResult buffer;
  cv::Mat mask = cv::Mat::zeros(alone.depth_mm.size(), CV_8U);
  long already = -1;
  EXPECT_EQ(markExplainedPixels(box, pose, alone.depth_mm, kCamera, 15.0, &buffer, &mask, &already), covered);
  EXPECT_EQ(already, 0);
  EXPECT_EQ(cv::countNonZero(mask), covered);
  EXPECT_EQ(cv::countNonZero(mask & (alone.depth_mm > 0.0f)), covered);  // only the box's pixels
  EXPECT_EQ(markExplainedPixels(box, pose, alone.depth_mm, kCamera, 15.0, &buffer, &mask, &already), covered);
  EXPECT_EQ(already, covered);
  cv::Mat behind = alone.depth_mm + 30.0f;
  behind.setTo(0.0f, alone.depth_mm <= 0.0f);
  cv::Mat none = cv::Mat::zeros(alone.depth_mm.size(), CV_8U);
  EXPECT_EQ(markExplainedPixels(box, pose, behind, kCamera, 15.0, &buffer, &none), 0);
  EXPECT_EQ(cv::countNonZero(none), 0);
}

// Two juice cartons upright side by side, 76 mm apart (a third of their 232 mm diameter:
// inside the peak suppression disc of half the diameter), in front of a wall. A small forest
// (level-1 views, 2 trees) and the verification: without explaining away one of them is found,
// with one pass both (centre within 0.1 x the diameter).
TEST(ExplainAway, FindsBothOfTwoCartonsSideBySide) {
  const ObjectModel carton = synth::bundledObject(2).model;
  const Forest forest = test::smallForest(carton, 2);
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  Eigen::Matrix3d upright;  // model z (the long axis) up the image, model y away from the camera
  upright.col(0) = Eigen::Vector3d(1, 0, 0), upright.col(1) = Eigen::Vector3d(0, 0, 1), upright.col(2) = Eigen::Vector3d(0, -1, 0);
  const Eigen::Matrix3d turned = upright * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<Rigid3d> truths = {poseAt(carton, upright, {-38, 0, 800}), poseAt(carton, turned, {38, 0, 800})};
  const Modalities scene =
      frameOf({{&carton, truths[0]}, {&carton, truths[1]}, {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 950})}});
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = 0;
  options.localisation.max_hypotheses = 3;
  options.keep_trace = false;
  const Eigen::Vector3d centre = carton.bboxCentre().cast<double>();
  auto found = [&](int passes) {
    options.explain_away.explain_away_passes = passes;
    const DetectionResult r = detect(forest, scene, kCamera, options, &carton);
    int count = 0;
    for (const Rigid3d& truth : truths) {
      bool near = false;
      for (const Hypothesis& h : r.hypotheses)
        near |= h.valid && (h.cam_from_model * centre - truth * centre).norm() < 0.1 * carton.diameter();
      count += near;
    }
    return count;
  };
  const int without = found(0), with = found(1);
  std::printf("cartons found without explaining away %d, with %d\n", without, with);
  EXPECT_EQ(without, 1);
  EXPECT_EQ(with, 2);
  options.explain_away.explain_away_passes = -1;
  EXPECT_NE(options.validate().find("explain_away.explain_away_passes"), std::string::npos);
}

}  // namespace lchf::detector
