#include "render/viewpoints.h"

#include <gtest/gtest.h>

namespace lchf {

TEST(Viewpoints, IcosahedronLevelsHaveTheRightCounts) {
  const int expected[] = {12, 42, 162, 642, 2562};
  for (int level = 0; level <= 4; ++level) {
    const auto v = icosahedronVertices(level);
    EXPECT_EQ(static_cast<int>(v.size()), expected[level]);
    for (const auto& p : v) EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  }
  ViewpointOptions upper;
  upper.level = 2;
  upper.upper_hemisphere_only = true;
  const auto views = sampleViewpoints(upper);
  EXPECT_GT(views.size(), 81u);  // half of 162 plus the equator
  EXPECT_LT(views.size(), 162u);
}

TEST(Viewpoints, CamerasLookAtTheCentreWithImageDownAlongModelMinusZ) {
  ViewpointOptions options;
  options.level = 3;
  options.radii_mm = {500, 900};
  options.in_plane_rotations = 1;
  const auto views = sampleViewpoints(options);
  EXPECT_EQ(views.size(), 642u * 2);
  for (const Rigid3d& cam_from_model : views) {
    EXPECT_LT(checkRotation(cam_from_model.rotation).orthogonality_error, 1e-9);
    EXPECT_NEAR(cam_from_model.rotation.determinant(), 1.0, 1e-9);
    // The model origin is on the optical axis, in front of the camera.
    const Eigen::Vector3d origin_in_cam = cam_from_model.translation;
    EXPECT_NEAR(origin_in_cam.x(), 0.0, 1e-9);
    EXPECT_NEAR(origin_in_cam.y(), 0.0, 1e-9);
    EXPECT_TRUE(std::abs(origin_in_cam.z() - 500) < 1e-9 || std::abs(origin_in_cam.z() - 900) < 1e-9);
    // Model "down" never points up in the image.
    const Eigen::Vector3d down_in_cam = cam_from_model.rotation * Eigen::Vector3d(0, 0, -1);
    EXPECT_GE(down_in_cam.y(), -1e-9);
  }
}

TEST(Viewpoints, InPlaneRotationsRollAboutTheOpticalAxis) {
  ViewpointOptions options;
  options.level = 0;
  options.in_plane_rotations = 4;
  const auto views = sampleViewpoints(options);
  ASSERT_EQ(views.size(), 48u);
  EXPECT_NEAR(rotationAngleDeg(views[0].rotation, views[1].rotation), 90.0, 1e-9);
  EXPECT_LT((views[0].translation - views[1].translation).norm(), 1e-9);
  options.level = 7;
  EXPECT_THROW(sampleViewpoints(options), std::invalid_argument);
}

}  // namespace lchf
