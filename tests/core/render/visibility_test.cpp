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

namespace lchf {

TEST(Visibility, BoxesAreTheToolkitsLastMinusFirstPixelAndMinusOnesWhenHidden) {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8U);
  EXPECT_EQ(boundingBoxOf(mask), (BBox{-1, -1, -1, -1}));
  mask.at<uint8_t>(7, 12) = 255;
  EXPECT_EQ(boundingBoxOf(mask), (BBox{12, 7, 0, 0}));  // one pixel: width and height 0
  mask(cv::Rect(10, 5, 10, 4)).setTo(255);               // columns 10-19, rows 5-8
  EXPECT_EQ(boundingBoxOf(mask), (BBox{10, 5, 9, 3}));
  // A box entirely behind a wall: nothing visible, both boxes -1s.
  const Intrinsics k{500.0, 500.0, 319.5, 239.5, 640, 480};
  auto box = std::make_shared<ObjectModel>(test::makeBox(100, 100, 100));
  const Rigid3d pose(Eigen::Matrix3d::Identity(), {0, 0, 1000});
  const cv::Mat wall(480, 640, CV_32F, cv::Scalar(500.0f));
  const auto v = computeVisibility(k, wall, {{box, pose}});
  EXPECT_EQ(v[0].info.px_count_visib, 0);
  EXPECT_GT(v[0].info.px_count_all, 0);
  EXPECT_EQ(v[0].info.bbox_obj, (BBox{-1, -1, -1, -1}));
  EXPECT_EQ(v[0].info.bbox_visib, (BBox{-1, -1, -1, -1}));
}

TEST(Visibility, TheToleranceIsAlongTheRayAsInTheToolkit) {
  // A plate filling the image at 1000 mm, measured 13 mm in front of it everywhere: within the
  // 15 mm along the optical axis, beyond it along the oblique rays of the corners (x 1.28).
  const Intrinsics k{500.0, 500.0, 319.5, 239.5, 640, 480};
  auto plate = std::make_shared<ObjectModel>(test::makeBox(3000, 3000, 2));
  const Rigid3d pose(Eigen::Matrix3d::Identity(), {0, 0, 1001});
  const RenderResult alone = render(k, {{plate.get(), pose}});
  const cv::Mat measured = alone.depth_mm - 13.0f;
  const auto v = computeVisibility(k, measured, {{plate, pose}});
  EXPECT_EQ(v[0].mask_visib.at<uint8_t>(240, 320), 255);
  EXPECT_EQ(v[0].mask_visib.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(v[0].mask_visib.at<uint8_t>(479, 639), 0);
  // Exactly the pixels whose ray is at most 15/13 times the depth.
  long expected = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const double rx = (x - k.cx) / k.fx, ry = (y - k.cy) / k.fy;
      expected += 13.0 * std::sqrt(rx * rx + ry * ry + 1.0) <= 15.0;
    }
  EXPECT_NEAR(static_cast<double>(v[0].info.px_count_visib), static_cast<double>(expected), 0.002 * expected);
}

}  // namespace lchf
