#include "annotation/instance_placement.h"

#include <gtest/gtest.h>

#include "eval/pose_error.h"
#include "render/rasterizer.h"
#include "render/viewpoints.h"
#include "test_support.h"

namespace lchf::annotation {
namespace {

const Intrinsics kK{575.0, 575.0, 319.5, 239.5, 640, 480};

Rigid3d worldFromModel() {
  return {Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1.0, 0.3).normalized()).toRotationMatrix(), Eigen::Vector3d(20, -10, 30)};
}

Rigid3d nudged(const Rigid3d& pose, double mm, double deg) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d(1, -1, 0.5).normalized()).toRotationMatrix();
  return {r * pose.rotation, pose.translation + Eigen::Vector3d(mm, -0.5 * mm, 0.7 * mm)};
}

// Two views of a box standing in the world, rendered as "measured" depth.
std::vector<RegisteredDepth> viewsOf(const ObjectModel& model) {
  std::vector<RegisteredDepth> views;
  int id = 0;
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(500, 200, 400), Eigen::Vector3d(-300, 450, 350)}) {
    const Rigid3d cam_from_world = lookAt(eye, Eigen::Vector3d(20, -10, 30));
    const RenderResult r = render(kK, {{&model, cam_from_world * worldFromModel()}});
    views.push_back({id++, r.depth_mm, kK, cam_from_world.inverse()});
  }
  return views;
}

TEST(InstancePlacement, PointPairsGiveTheWorldPose) {
  const std::vector<Eigen::Vector3d> model_points{{0, 0, 0}, {50, 0, 0}, {0, 30, 10}, {10, 10, 40}};
  std::vector<Eigen::Vector3d> scene;
  for (const auto& m : model_points) scene.push_back(worldFromModel() * m);
  const PlacementResult r = placeFromPointPairs(model_points, scene);
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_LT((r.world_from_model.translation - worldFromModel().translation).norm(), 1e-9);
  EXPECT_NE(placeFromPointPairs({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).failure.find("point pairs"),
            std::string::npos);
}

TEST(InstancePlacement, PnpWithTheRealIntrinsicsGivesTheWorldPose) {
  const Rigid3d world_from_cam = lookAt(Eigen::Vector3d(400, 300, 500), Eigen::Vector3d::Zero()).inverse();
  const std::vector<Eigen::Vector3d> model_points{{-40, -30, -20}, {40, -30, -20}, {40, 30, -20}, {-40, 30, 20},
                                                  {0, 0, 25},      {35, 25, 20},   {-30, 10, -5}};
  std::vector<Eigen::Vector2d> pixels;
  for (const auto& m : model_points) {
    pixels.push_back(kK.project(camFromModel(world_from_cam, worldFromModel()) * m));
  }
  pixels[6] += Eigen::Vector2d(40, -25);  // one wrong pick
  const PlacementResult r = placeFromImagePoints(model_points, pixels, kK, world_from_cam);
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.inliers.size(), 6u);
  EXPECT_LT((r.world_from_model.translation - worldFromModel().translation).norm(), 1e-3);
  EXPECT_LT(rotationAngleDeg(r.world_from_model.rotation, worldFromModel().rotation), 1e-3);
  EXPECT_LT(r.rmse, 1e-3);
  EXPECT_NE(placeFromImagePoints({model_points.begin(), model_points.begin() + 3}, {pixels.begin(), pixels.begin() + 3}, kK,
                                 world_from_cam).failure.find("at least 4"), std::string::npos);
  EXPECT_FALSE(placeFromImagePoints(model_points, pixels, Intrinsics{}, world_from_cam).ok());
}

TEST(InstancePlacement, IcpOnTheFusedCloudRecoversAnOffsetPose) {
  const ObjectModel box = test::makeBox(80.0f, 50.0f, 60.0f);
  const std::vector<RegisteredDepth> views = viewsOf(box);
  const std::vector<Eigen::Vector3f> fused = fuseRegisteredClouds(views, 1);
  ASSERT_GT(fused.size(), 5000u);
  const Rigid3d start = nudged(worldFromModel(), 4.0, 3.0);
  const InstanceFit fit = refineInstanceWithIcp(box, start, fused, views);
  ASSERT_TRUE(fit.ok()) << fit.failure;
  std::vector<Eigen::Vector3f> corners;
  for (float x : {-40.f, 40.f})
    for (float y : {-25.f, 25.f})
      for (float z : {-30.f, 30.f}) corners.emplace_back(x, y, z);
  EXPECT_GT(eval::addError(corners, start, worldFromModel()), 4.0);
  EXPECT_LT(eval::addError(corners, fit.world_from_model, worldFromModel()), 0.3);
  // Point-to-point distances to a cloud sampled about 1 mm apart: not zero even at the truth.
  EXPECT_LT(fit.rmse_mm, 1.0);
  EXPECT_GT(fit.inlier_fraction, 0.95);
  // Point-to-plane against the cloud with normals does at least as well.
  const OrientedCloud oriented = fuseRegisteredOrientedClouds(views, 1);
  ASSERT_EQ(oriented.points.size(), oriented.normals.size());
  const InstanceFit planar = refineInstanceWithIcp(box, start, oriented, views);
  ASSERT_TRUE(planar.ok()) << planar.failure;
  EXPECT_LT(eval::addError(corners, planar.world_from_model, worldFromModel()), 0.3);
  // One frame alone: its own cloud and view.
  const std::vector<RegisteredDepth> one{views[0]};
  const InstanceFit single = refineInstanceWithIcp(box, start, fuseRegisteredOrientedClouds(one, 1), one);
  ASSERT_TRUE(single.ok()) << single.failure;
  EXPECT_LT(eval::addError(corners, single.world_from_model, worldFromModel()), 0.5);
  // Nothing near the instance: a clear failure, the pose unchanged.
  const InstanceFit far = refineInstanceWithIcp(box, Rigid3d(Eigen::Matrix3d::Identity(), {900, 0, 0}), fused, views);
  EXPECT_FALSE(far.ok());
  EXPECT_EQ(far.world_from_model.translation, Eigen::Vector3d(900, 0, 0));
}

TEST(InstancePlacement, DepthDifferenceIsZeroAtTheTruthAndShowsAnOffset) {
  const ObjectModel box = test::makeBox(80.0f, 50.0f, 60.0f);
  const Rigid3d cam_from_model(Eigen::Matrix3d::Identity(), {0, 0, 600});
  const cv::Mat measured = render(kK, {{&box, cam_from_model}}).depth_mm;
  const cv::Mat same = depthDifferenceMap(box, cam_from_model, measured, kK);
  ASSERT_EQ(same.type(), CV_32F);
  EXPECT_TRUE(std::isnan(same.at<float>(0, 0)));
  EXPECT_NEAR(same.at<float>(240, 320), 0.0f, 1e-3);
  const cv::Mat pushed = depthDifferenceMap(box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 605}), measured, kK);
  EXPECT_NEAR(pushed.at<float>(240, 320), 5.0f, 1e-3);
}

}  // namespace
}  // namespace lchf::annotation
