#include "annotation/registration_icp.h"

#include <gtest/gtest.h>

#include "annotation/point_icp.h"
#include "render/rasterizer.h"
#include "render/viewpoints.h"
#include "test_support.h"

namespace lchf::annotation {
namespace {

const Intrinsics kK{575.0, 575.0, 319.5, 239.5, 640, 480};

// A table with a few boxes: enough relief to fix all six degrees of freedom.
struct Scene {
  std::vector<ObjectModel> models;
  std::vector<Rigid3d> world_from_model;
  Scene() {
    models.push_back(test::makeBox(900.0f, 900.0f, 20.0f));
    world_from_model.push_back(Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, -10}));
    const Eigen::Vector3d places[] = {{-120, 80, 40}, {100, -60, 30}, {40, 150, 60}, {-60, -140, 45}};
    for (int i = 0; i < 4; ++i) {
      models.push_back(test::makeBox(70.0f + 10 * i, 50.0f, 2 * static_cast<float>(places[i].z())));
      world_from_model.push_back(Rigid3d(Eigen::AngleAxisd(0.5 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix(), places[i]));
    }
  }
  RegisteredDepth view(int im_id, const Eigen::Vector3d& eye) const {
    const Rigid3d cam_from_world = lookAt(eye, Eigen::Vector3d(0, 0, 30));
    std::vector<RenderInstance> instances;
    for (size_t i = 0; i < models.size(); ++i) instances.push_back({&models[i], cam_from_world * world_from_model[i]});
    return {im_id, render(kK, instances).depth_mm, kK, cam_from_world.inverse()};
  }
};

Rigid3d nudged(const Rigid3d& pose, double mm, double deg) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  return {r * pose.rotation, pose.translation + Eigen::Vector3d(mm, -0.6 * mm, 0.4 * mm)};
}

TEST(RegistrationIcp, RefinesEveryFrameTowardsTheTruthWithTheReferenceFixed) {
  const Scene scene;
  std::vector<RegisteredDepth> truth, start;
  for (int f = 0; f < 4; ++f) {
    const double a = 0.2 * f;
    truth.push_back(scene.view(f, Eigen::Vector3d(700 * std::cos(a), 700 * std::sin(a), 550)));
  }
  start = truth;
  for (int f = 1; f < 4; ++f) start[static_cast<size_t>(f)].world_from_cam = nudged(truth[static_cast<size_t>(f)].world_from_cam, 2.0, 0.25);  // what keypoints give
  const RegistrationIcpResult r = refineRegistrationWithIcp(start, 0);
  EXPECT_EQ(r.world_from_cam.at(0).translation, truth[0].world_from_cam.translation);
  for (int f = 1; f < 4; ++f) {
    const Rigid3d& t = truth[static_cast<size_t>(f)].world_from_cam;
    EXPECT_TRUE(r.frames.at(f).failure.empty()) << r.frames.at(f).failure;
    EXPECT_LT((r.world_from_cam.at(f).translation - t.translation).norm(), 0.3) << f;
    EXPECT_LT(rotationAngleDeg(r.world_from_cam.at(f).rotation, t.rotation), 0.05) << f;
  }
}

TEST(RegistrationIcp, AFrameWithoutDepthKeepsItsPose) {
  const Scene scene;
  std::vector<RegisteredDepth> frames{scene.view(0, {700, 0, 550}), scene.view(1, {650, 250, 550})};
  frames[1].depth_mm = cv::Mat();
  const RegistrationIcpResult r = refineRegistrationWithIcp(frames, 0);
  EXPECT_FALSE(r.frames.at(1).failure.empty());
  EXPECT_EQ(r.world_from_cam.at(1).translation, frames[1].world_from_cam.translation);
}

TEST(FramePairIcp, RecoversTheRelativePoseOfTwoViews) {
  const Scene scene;
  const RegisteredDepth a = scene.view(0, {700, 0, 550}), b = scene.view(1, {650, 250, 550});
  const Rigid3d truth = a.world_from_cam.inverse() * b.world_from_cam;  // cam_a_from_cam_b
  const PointIcpResult r = refineFramePairWithIcp(a.depth_mm, kK, b.depth_mm, kK, nudged(truth, 4.0, 1.0));
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_LT((r.target_from_source.translation - truth.translation).norm(), 1.0);
  EXPECT_LT(rotationAngleDeg(r.target_from_source.rotation, truth.rotation), 0.2);
  EXPECT_GT(r.inlier_fraction, 0.5);
  EXPECT_FALSE(refineFramePairWithIcp(cv::Mat(), kK, b.depth_mm, kK, truth).ok());
}

}  // namespace
}  // namespace lchf::annotation
