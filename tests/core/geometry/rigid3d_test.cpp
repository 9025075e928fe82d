#include "geometry/rigid3d.h"

#include <gtest/gtest.h>

#include "geometry/camera.h"

namespace lchf {

TEST(Rigid3d, CompositionAndInverseCancelLikeFractions) {
  const Rigid3d b_from_a(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                         Eigen::Vector3d(10, -20, 30));
  const Rigid3d c_from_b(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                         Eigen::Vector3d(5, 6, 7));
  const Eigen::Vector3d x_in_a(1, 2, 3);
  const Rigid3d c_from_a = c_from_b * b_from_a;
  EXPECT_LT((c_from_a * x_in_a - c_from_b * (b_from_a * x_in_a)).norm(), 1e-12);
  EXPECT_LT((b_from_a.inverse() * (b_from_a * x_in_a) - x_in_a).norm(), 1e-12);
  EXPECT_LT((c_from_a.matrix() - c_from_b.matrix() * b_from_a.matrix()).norm(), 1e-12);
}

TEST(Rigid3d, RotationCheckRejectsScaledAndMirrored) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(checkRotation(r).isRotation(1e-6));
  EXPECT_FALSE(checkRotation(2.0 * r).isRotation(1e-3));
  Eigen::Matrix3d mirrored = r;
  mirrored.col(0) *= -1.0;
  EXPECT_FALSE(checkRotation(mirrored).isRotation(1e-3));
  EXPECT_NEAR(rotationAngleDeg(r, Eigen::Matrix3d::Identity()), 0.7 * 180.0 / M_PI, 1e-9);
}

TEST(Rigid3d, NearestRotationRepairsRounding) {
  Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  r(0, 1) += 1e-6;
  const Eigen::Matrix3d fixed = nearestRotation(r);
  EXPECT_LT(checkRotation(fixed).orthogonality_error, 1e-12);
  EXPECT_NEAR(fixed.determinant(), 1.0, 1e-12);
}

TEST(Intrinsics, ProjectBackProjectRoundTrip) {
  Intrinsics k{572.4, 573.6, 325.3, 242.0, 640, 480};
  const Eigen::Vector3d p(12.0, -30.0, 850.0);
  const Eigen::Vector2d uv = k.project(p);
  EXPECT_LT((k.backProject(uv.x(), uv.y(), p.z()) - p).norm(), 1e-9);
  EXPECT_EQ(Intrinsics::fromMatrix(k.matrix(), 640, 480), k);
  // The principal point projects from the optical axis.
  EXPECT_LT((k.project({0, 0, 100}) - Eigen::Vector2d(325.3, 242.0)).norm(), 1e-12);
}

}  // namespace lchf
