#include "annotation/keypoint_lift.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace lchf::annotation {
namespace {

const Intrinsics kK{575.0, 575.0, 319.5, 239.5, 640, 480};

// Depth of the plane n . x = d seen by kK: exact per pixel centre.
cv::Mat planeDepth(const Eigen::Vector3d& n, double d) {
  cv::Mat depth(480, 640, CV_32F);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const Eigen::Vector3d ray((x - kK.cx) / kK.fx, (y - kK.cy) / kK.fy, 1.0);
      depth.at<float>(y, x) = static_cast<float>(d / n.dot(ray));
    }
  }
  return depth;
}

TEST(KeypointLift, SubPixelClickOnASlantedPlaneLandsOnThePlane) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, -0.6, -0.8).normalized();
  const double d = -700.0;
  const cv::Mat depth = planeDepth(n, d);
  const Eigen::Vector2d click(301.37, 198.81);
  const LiftResult r = liftKeypoint(depth, kK, click);
  ASSERT_TRUE(r.ok()) << r.failure;
  const Eigen::Vector3d ray((click.x() - kK.cx) / kK.fx, (click.y() - kK.cy) / kK.fy, 1.0);
  const Eigen::Vector3d truth = ray * (d / n.dot(ray));
  // Float depth storage limits the agreement, not the fit.
  EXPECT_LT((*r.point_in_cam - truth).norm(), 0.01);
  EXPECT_NEAR(kK.project(*r.point_in_cam).x(), click.x(), 1e-9);
  EXPECT_GT(r.depth_gradient.norm(), 0.5);  // the plane is slanted in v
}

TEST(KeypointLift, HolesAroundTheClickDoNotMatter) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(800.0f));
  cv::circle(depth, cv::Point(320, 240), 2, cv::Scalar(0.0f), -1);  // the click's own pixel is a hole
  depth.at<float>(243, 322) = std::numeric_limits<float>::quiet_NaN();
  const LiftResult r = liftKeypoint(depth, kK, {320.0, 240.0});
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_NEAR(r.depth_mm, 800.0, 1e-3);
}

TEST(KeypointLift, AClickNextToAnEdgeTakesTheSurfaceUnderIt) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(1000.0f));
  depth(cv::Rect(300, 200, 100, 100)).setTo(600.0f);  // a box in front, left edge at x = 300
  const LiftResult on_box = liftKeypoint(depth, kK, {301.2, 250.0});
  ASSERT_TRUE(on_box.ok());
  EXPECT_NEAR(on_box.depth_mm, 600.0, 1e-3);
  const LiftResult beside = liftKeypoint(depth, kK, {298.6, 250.0});
  ASSERT_TRUE(beside.ok());
  EXPECT_NEAR(beside.depth_mm, 1000.0, 1e-3);
}

TEST(KeypointLift, NoDepthNearTheClickIsReportedNotGuessed) {
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(800.0f));
  depth(cv::Rect(280, 200, 80, 80)).setTo(0.0f);
  const LiftResult r = liftKeypoint(depth, kK, {320.0, 240.0});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.failure.find("no depth"), std::string::npos) << r.failure;
  EXPECT_FALSE(liftKeypoint(depth, kK, {-3.0, 10.0}).ok());
  EXPECT_NE(liftKeypoint(depth, kK, {700.0, 10.0}).failure.find("outside"), std::string::npos);
  EXPECT_FALSE(liftKeypoint(cv::Mat(), kK, {10.0, 10.0}).ok());
  EXPECT_FALSE(liftKeypoint(cv::Mat(480, 640, CV_16U, cv::Scalar(5)), kK, {10.0, 10.0}).ok());
}

}  // namespace
}  // namespace lchf::annotation
