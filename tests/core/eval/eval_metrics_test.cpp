// The evaluation's metrics on hand-computed cases (issue 5): ADD and ADI, the kd-tree ADI
// against brute force, greedy one-to-one matching with don't-care instances, precision,
// recall and F1 over the score threshold.
#include <gtest/gtest.h>

#include <random>

#include "eval/matching.h"
#include "eval/pose_error.h"
#include "test_support.h"

namespace lchf::eval {
namespace {

Rigid3d pose(double angle_z, const Eigen::Vector3d& t) {
  return Rigid3d(Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t);
}

TEST(PoseError, AddOfTheExactPoseIsZeroAndOfATranslationItsLength) {
  const ObjectModel box = test::makeBox(100, 60, 40);
  const Rigid3d truth = pose(0.3, {10, -20, 700});
  EXPECT_EQ(addError(box.vertices, truth, truth), 0.0);
  const Eigen::Vector3d t(3, -4, 12);  // |t| = 13
  const Rigid3d moved(truth.rotation, truth.translation + t);
  EXPECT_NEAR(addError(box.vertices, moved, truth), 13.0, 1e-9);
  EXPECT_NEAR(adiError(box.vertices, truth, truth), 0.0, 1e-9);
}

TEST(PoseError, AdiOfASymmetricObjectUnderItsSymmetryIsZeroWhileAddIsNot) {
  // A box turned half a turn about its z axis occupies the same points.
  const ObjectModel box = test::makeBox(100, 60, 40);
  const Rigid3d truth = pose(0.2, {0, 0, 800});
  const Rigid3d turned(truth.rotation * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), truth.translation);
  EXPECT_NEAR(adiError(box.vertices, turned, truth), 0.0, 1e-6);
  // Each vertex lands on the one opposite: the mean distance is the half-diagonal x 2 in xy.
  EXPECT_NEAR(addError(box.vertices, turned, truth), std::hypot(100.0, 60.0), 1e-6);
  EXPECT_NEAR(poseError(box.vertices, true, turned, truth), 0.0, 1e-6);
  EXPECT_GT(poseError(box.vertices, false, turned, truth), 100.0);
}

TEST(PoseError, KdTreeAdiEqualsBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-50.0f, 50.0f);
  std::vector<Eigen::Vector3f> points(500);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  for (int k = 0; k < 5; ++k) {
    const Rigid3d truth = pose(0.1 * k, {0, 0, 600});
    const Rigid3d estimate(Eigen::AngleAxisd(0.05 + 0.1 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() *
                               truth.rotation,
                           truth.translation + Eigen::Vector3d(k, -2.0 * k, 3));
    EXPECT_NEAR(adiError(points, estimate, truth), adiErrorBruteForce(points, estimate, truth), 1e-4) << k;
  }
}

ResultRow detection(double score, double x) {
  ResultRow r;
  r.obj_id = 1;
  r.score = score;
  r.cam_from_model = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 500));
  return r;
}

GtForMatching gt(double x, double visib) {
  GtForMatching g;
  g.instance.obj_id = 1;
  g.instance.cam_from_model = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 500));
  g.visib_fract = visib;
  return g;
}

double translationError(const ResultRow& d, const GtInstance& g) {
  return (d.cam_from_model.translation - g.cam_from_model.translation).norm();
}

TEST(Matching, GreedyOneToOneWithDontCareAndHandComputedPrecisionRecall) {
  // Diameter 100, k_m 0.15: correct within 15 mm. Instances at x = 0 and 200 count; the one at
  // x = 400 is 5% visible: don't care.
  const std::vector<GtForMatching> truth{gt(0, 0.8), gt(200, 0.5), gt(400, 0.05)};
  const std::vector<ResultRow> detections{
      detection(0.9, 5),    // TP (instance 0)
      detection(0.8, 3),    // instance 0 is taken: FP (a duplicate)
      detection(0.7, 402),  // the don't-care instance: neither
      detection(0.6, 190),  // TP (instance 1, 10 mm off)
      detection(0.5, 900),  // nothing near: FP
  };
  const ImageMatch m = matchImage(detections, truth, 100.0, MatchOptions{}, translationError);
  EXPECT_EQ(m.relevant_gt, 2);
  ASSERT_EQ(m.detections.size(), 5u);
  EXPECT_TRUE(m.detections[0].true_positive);
  EXPECT_FALSE(m.detections[1].true_positive);
  EXPECT_FALSE(m.detections[1].dont_care);
  EXPECT_TRUE(m.detections[2].dont_care);
  EXPECT_TRUE(m.detections[3].true_positive);
  EXPECT_NEAR(m.detections[3].error_mm, 10.0, 1e-9);
  EXPECT_FALSE(m.detections[4].true_positive);
  const PrSummary pr = precisionRecall({m});
  // Thresholds 0.9: P 1, R 1/2; 0.8: P 1/2, R 1/2; 0.6: P 2/3, R 1; 0.5: P 1/2, R 1 (0.7 is the
  // don't-care one: no point of its own).
  ASSERT_EQ(pr.curve.size(), 4u);
  EXPECT_NEAR(pr.curve[0].precision, 1.0, 1e-12);
  EXPECT_NEAR(pr.curve[0].recall, 0.5, 1e-12);
  EXPECT_NEAR(pr.curve[2].precision, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(pr.curve[2].recall, 1.0, 1e-12);
  EXPECT_NEAR(pr.curve[3].precision, 0.5, 1e-12);
  // Best F1: 2 (2/3)(1) / (2/3 + 1) = 0.8 at threshold 0.6.
  EXPECT_NEAR(pr.best_f1, 0.8, 1e-12);
  EXPECT_EQ(pr.best_threshold, 0.6);
  // A stricter k_m turns the 10 mm detection into a false positive.
  MatchOptions strict_options;
  strict_options.k_m = 0.05;
  const ImageMatch strict = matchImage(detections, truth, 100.0, strict_options, translationError);
  EXPECT_FALSE(strict.detections[3].true_positive);
  // Missing everything: recall 0, F1 0; no detections at all: an empty curve.
  const ImageMatch none = matchImage({}, truth, 100.0, MatchOptions{}, translationError);
  EXPECT_EQ(precisionRecall({none}).best_f1, 0.0);
  EXPECT_TRUE(precisionRecall({none}).curve.empty());
}

TEST(Matching, ScoresAreMatchedHighestFirstWhateverTheInputOrder) {
  // Two detections compete for one instance: the higher score takes it.
  const std::vector<GtForMatching> truth{gt(0, 1.0)};
  const ImageMatch m = matchImage({detection(0.2, 1), detection(0.7, 8)}, truth, 100.0, MatchOptions{}, translationError);
  ASSERT_EQ(m.detections.size(), 2u);
  EXPECT_EQ(m.detections[0].detection.score, 0.7);
  EXPECT_TRUE(m.detections[0].true_positive);
  EXPECT_FALSE(m.detections[1].true_positive);
}

}  // namespace
}  // namespace lchf::eval
