#include "annotation/rigid_fit.h"

#include <gtest/gtest.h>

#include <random>

namespace lchf::annotation {
namespace {

Rigid3d somePose() {
  return {Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), Eigen::Vector3d(40, -25, 600)};
}

std::vector<Eigen::Vector3d> randomPoints(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

TEST(RigidFit, ThreeExactPairsGiveTheTransform) {
  std::mt19937_64 rng(1);
  const auto source = randomPoints(3, rng);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(somePose() * p);
  const RigidFitResult r = fitRigid(source, target);
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_LT((r.target_from_source.rotation - somePose().rotation).norm(), 1e-9);
  EXPECT_LT((r.target_from_source.translation - somePose().translation).norm(), 1e-7);
  EXPECT_EQ(r.inliers.size(), 3u);
  EXPECT_LT(r.rmse_mm, 1e-7);
}

TEST(RigidFit, RansacRejectsWrongPairsDeterministically) {
  std::mt19937_64 rng(2);
  const auto source = randomPoints(40, rng);
  std::vector<Eigen::Vector3d> target;
  std::normal_distribution<double> noise(0.0, 0.5);
  for (const auto& p : source) target.push_back(somePose() * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  for (int i : {3, 17, 25, 31}) target[static_cast<size_t>(i)] += Eigen::Vector3d(60, -30, 45);  // wrong clicks
  RigidFitOptions options;
  options.inlier_threshold_mm = 5.0;
  options.ransac_iterations = 200;  // fewer than the 9880 triples: random sampling
  const RigidFitResult a = fitRigid(source, target, options);
  ASSERT_TRUE(a.ok()) << a.failure;
  EXPECT_EQ(a.inliers.size(), 36u);
  for (int i : a.inliers) EXPECT_TRUE(i != 3 && i != 17 && i != 25 && i != 31);
  EXPECT_LT((a.target_from_source.translation - somePose().translation).norm(), 1.0);
  EXPECT_LT(a.rmse_mm, 1.5);
  const RigidFitResult b = fitRigid(source, target, options);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.target_from_source.rotation, b.target_from_source.rotation);
  // Plain least squares is pulled away by the outliers.
  options.use_ransac = false;
  EXPECT_GT((fitRigid(source, target, options).target_from_source.translation - somePose().translation).norm(), 2.0);
}

TEST(RigidFit, DegenerateSetsAreRejectedWithAReason) {
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}, {35, 0.1, 0}};
  const RigidFitResult collinear = fitRigid(line, line);
  EXPECT_FALSE(collinear.ok());
  EXPECT_NE(collinear.failure.find("collinear"), std::string::npos) << collinear.failure;
  const std::vector<Eigen::Vector3d> blob{{1, 1, 1}, {1.1, 1, 1}, {1, 1.2, 1}};
  EXPECT_NE(fitRigid(blob, blob).failure.find("coincide"), std::string::npos);
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {10, 0, 0}};
  EXPECT_NE(fitRigid(two, two).failure.find("at least 3"), std::string::npos);
  const std::vector<Eigen::Vector3d> three{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
  EXPECT_NE(fitRigid(three, two).failure.find("different numbers"), std::string::npos);
  std::vector<Eigen::Vector3d> bad = three;
  bad[1].x() = std::nan("");
  EXPECT_NE(fitRigid(three, bad).failure.find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace lchf::annotation
