#include "render/visibility.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lchf {

TEST(Visibility, OccludedPixelsAreExactlyTheOccludersOverlap) {
  const Intrinsics k{500.0, 500.0, 319.5, 239.5, 640, 480};
  auto box = std::make_shared<ObjectModel>(test::makeBox(100, 100, 100));
  const Rigid3d far_pose(Eigen::Matrix3d::Identity(), {0, 0, 1000});
  // An occluder covering exactly the left half of the far box's front face (x < 0).
  auto occluder = std::make_shared<ObjectModel>(test::makeBox(100, 200, 10));
  const Rigid3d occluder_pose(Eigen::Matrix3d::Identity(), {-25.0, 0, 500});  // spans x in [-75, 25] at z 500
  const RenderResult scene = render(k, {{box.get(), far_pose}, {occluder.get(), occluder_pose}});
  const auto v = computeVisibility(k, scene.depth_mm, {{box, far_pose}});
  ASSERT_EQ(v.size(), 1u);
  // Every box pixel behind the occluder is hidden (the occluder is 450 mm nearer, far beyond
  // the 15 mm tolerance) and every other is visible.
  const long overlap = cv::countNonZero(v[0].mask & (scene.instance_id == 2));
  EXPECT_EQ(v[0].info.px_count_visib, v[0].info.px_count_all - overlap);
  EXPECT_EQ(v[0].info.px_count_valid, v[0].info.px_count_all);
  EXPECT_NEAR(v[0].info.visib_fract, double(v[0].info.px_count_visib) / v[0].info.px_count_all, 1e-12);
  EXPECT_GT(overlap, 0);
  EXPECT_LT(v[0].info.visib_fract, 1.0);
}

TEST(Visibility, PartsOutsideTheImageCountInPxCountAllAndBboxObj) {
  const Intrinsics k{500.0, 500.0, 319.5, 239.5, 640, 480};
  auto box = std::make_shared<ObjectModel>(test::makeBox(100, 100, 100));
  // Centred on the left image border.
  const Rigid3d pose(Eigen::Matrix3d::Identity(), {-319.5 * 950.0 / 500.0, 0, 1000});
  const RenderResult scene = render(k, {{box.get(), pose}});
  const auto v = computeVisibility(k, scene.depth_mm, {{box, pose}});
  EXPECT_LT(v[0].info.bbox_obj.x, -20);
  EXPECT_EQ(v[0].info.bbox_visib.x, 0);
  // About a third of the silhouette (front face half and the side face seen in perspective)
  // lies left of the image.
  EXPECT_GT(v[0].info.px_count_all, cv::countNonZero(v[0].mask) * 13 / 10);
  EXPECT_EQ(v[0].info.px_count_visib, cv::countNonZero(v[0].mask));
  EXPECT_LT(v[0].info.visib_fract, 0.8);
}

}  // namespace lchf

namespace lchf {

TEST(Visibility, PlateHidingTheLeftHalfGivesHalfVisibility) {
  const Intrinsics k{500.0, 500.0, 319.5, 239.5, 640, 480};
  auto box = std::make_shared<ObjectModel>(test::makeBox(100, 100, 100));
  // Box centred on the optical axis: its silhouette is its front face, centred on cx.
  const Rigid3d box_pose(Eigen::Matrix3d::Identity(), {0, 0, 1000});
  // A plate at z = 500 whose right edge is at x = 0 (projects onto u = cx) hides x < 0.
  auto plate = std::make_shared<ObjectModel>(test::makeBox(400, 400, 2));
  const Rigid3d plate_pose(Eigen::Matrix3d::Identity(), {-200, 0, 500});
  const RenderResult scene = render(k, {{box.get(), box_pose}, {plate.get(), plate_pose}});
  const auto v = computeVisibility(k, scene.depth_mm, {{box, box_pose}});
  // Half a column of 52 is on the line: 0.5 within 1/52.
  EXPECT_NEAR(v[0].info.visib_fract, 0.5, 0.02);
  EXPECT_EQ(v[0].info.bbox_visib.x, 320);
}

}  // namespace lchf
