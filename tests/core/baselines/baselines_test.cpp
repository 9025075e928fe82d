// The LINEMOD and PPF baselines (OpenCV contrib) on an easy generated scene: one object
// standing on a table, seen from a direction between the training views, off the image centre,
// at a distance between the template distances. Each must recover the pose within 0.1 x the
// diameter (ADD), as issue 5 asks.
#include <gtest/gtest.h>

#include <chrono>

#include "baselines/depth_consistency.h"
#include "baselines/linemod_baseline.h"
#include "baselines/ppf_baseline.h"
#include "eval/pose_error.h"
#include "render/rasterizer.h"
#include "render/viewpoints.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf::baselines {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};
// The bundled camera: not symmetric in shape, so a depth-only method (PPF) can tell its pose.
// (Measured on the same scene: PPF turns the cup 33 degrees about its axis, the handle being
// a few points, and the joystick 163 degrees; both are depth-symmetric but for small parts.)
constexpr int kObject = 5;

struct EasyScene {
  std::shared_ptr<ObjectModel> model;
  ObjectModel table;
  Rigid3d cam_from_model;
  cv::Mat colour, depth_mm;
};

EasyScene easyScene(int obj_id, const Intrinsics& camera = kCamera) {
  EasyScene s;
  s.model = std::make_shared<ObjectModel>(synth::bundledObject(obj_id).model);
  const float bottom = s.model->bboxMin().z();
  s.table = test::makeBox(700, 700, 20);
  // Model frame = world frame, z up; the camera 750 mm away, 40 degrees above the table.
  const Eigen::Vector3d eye = 750.0 * Eigen::Vector3d(0.45, -0.62, 0.64).normalized();
  const Rigid3d cam_from_world = lookAt(eye, Eigen::Vector3d(-60, 40, 0));
  s.cam_from_model = cam_from_world;
  const Rigid3d world_from_table(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, bottom - 10.0));
  RenderOptions look;
  look.want_colour = true;
  look.default_albedo = {90, 120, 150};  // the table: a brownish grey
  const RenderResult r = render(camera, {{s.model.get(), s.cam_from_model}, {&s.table, cam_from_world * world_from_table}}, look);
  s.colour = r.colour;
  s.depth_mm = r.depth_mm;
  return s;
}

double addOfBest(const std::vector<BaselineDetection>& found, const EasyScene& s) {
  if (found.empty()) return 1e9;
  return eval::addError(eval::evaluationPoints(*s.model), found.front().cam_from_model, s.cam_from_model);
}

TEST(DepthConsistency, TruePoseAgreesShiftedPoseDoesNot) {
  const EasyScene s = easyScene(kObject);
  EXPECT_GT(depthConsistency(*s.model, s.cam_from_model, s.depth_mm, kCamera).score, 0.99);
  Rigid3d forward = s.cam_from_model;
  forward.translation.z() -= 60.0;  // floats in front: occluding nothing, measured farther
  EXPECT_LT(depthConsistency(*s.model, forward, s.depth_mm, kCamera).score, 0.05);
  Rigid3d behind = s.cam_from_model;
  behind.translation.z() += 200.0;  // hidden behind the table: nothing counts
  EXPECT_EQ(depthConsistency(*s.model, behind, s.depth_mm, kCamera).agreeing, 0);
}

TEST(LinemodBaseline, RecoversThePoseOnAnEasyScene) {
  const EasyScene s = easyScene(kObject);
  LinemodOptions options;
  options.viewpoints.level = 2;
  options.viewpoints.upper_hemisphere_only = true;
  const auto t0 = std::chrono::steady_clock::now();
  LinemodBaseline linemod(s.model, kObject, options);
  const auto t1 = std::chrono::steady_clock::now();
  const auto found = linemod.detect(s.colour, s.depth_mm, kCamera);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_FALSE(found.empty());
  const double add = addOfBest(found, s);
  std::printf("[ linemod ] %d templates in %.2f s, detect %.2f s, best score %.2f, ADD %.1f mm (diameter %.0f)\n",
              linemod.templateCount(), std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count(), found.front().score, add, s.model->diameter());
  EXPECT_LT(add, 0.1 * s.model->diameter());
  EXPECT_GT(found.front().depth_consistency, 0.8);
}

// Without ICP the pose comes from the match alone (template offset, median depth, ray turn),
// on a 600x450 frame (no multiple of cv::linemod's T; padded to 640x480). Larger frames are a
// clear error: cv::linemod crashed on 720x560 here.
TEST(LinemodBaseline, PoseFromTheMatchAloneOnAnOddFrameSize) {
  const Intrinsics camera{575.0, 575.0, 299.5, 224.5, 600, 450};
  const EasyScene s = easyScene(kObject, camera);
  LinemodOptions options;
  options.viewpoints.level = 2;
  options.viewpoints.upper_hemisphere_only = true;
  LinemodBaseline linemod(s.model, kObject, options);
  BaselineOptions no_icp;
  no_icp.icp_refine = false;
  const auto found = linemod.detect(s.colour, s.depth_mm, camera, no_icp);
  ASSERT_FALSE(found.empty());
  const double add = addOfBest(found, s);
  std::printf("[ linemod ] without ICP at 600x450: ADD %.1f mm, rotation error %.1f deg\n", add,
              rotationAngleDeg(found.front().cam_from_model.rotation, s.cam_from_model.rotation));
  EXPECT_LT(add, 0.25 * s.model->diameter());
  const cv::Mat big(540, 720, CV_8UC3, cv::Scalar(0, 0, 0));
  try {
    linemod.detect(big, cv::Mat(540, 720, CV_32F, cv::Scalar(0.0f)), camera, no_icp);
    ADD_FAILURE() << "expected an error for 720x540";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("720x540"), std::string::npos) << e.what();
  }
}

TEST(PpfBaseline, RecoversThePoseOnAnEasyScene) {
  const EasyScene s = easyScene(kObject);
  const auto t0 = std::chrono::steady_clock::now();
  PpfBaseline ppf(s.model, kObject);
  const auto t1 = std::chrono::steady_clock::now();
  const auto found = ppf.detect(s.depth_mm, kCamera);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_FALSE(found.empty());
  const double add = addOfBest(found, s);
  std::printf("[ ppf ] trained in %.2f s, detect %.2f s, best score %.2f, ADD %.1f mm (diameter %.0f)\n",
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
              found.front().score, add, s.model->diameter());
  EXPECT_LT(add, 0.1 * s.model->diameter());
}

TEST(Baselines, BadInputIsRefused) {
  const EasyScene s = easyScene(kObject);
  LinemodOptions bad;
  bad.radii_mm = {};
  EXPECT_THROW(LinemodBaseline(s.model, kObject, bad), std::invalid_argument);
  PpfOptions bad_ppf;
  bad_ppf.model_points = 3;
  EXPECT_THROW(PpfBaseline(s.model, kObject, bad_ppf), std::invalid_argument);
  EXPECT_THROW(sampleSurface(ObjectModel{}, 10, 1), std::invalid_argument);
  PpfBaseline ppf(s.model, kObject);
  EXPECT_THROW(ppf.detect(cv::Mat(10, 10, CV_16U), kCamera), std::invalid_argument);
  EXPECT_TRUE(ppf.detect(cv::Mat::zeros(480, 640, CV_32F), kCamera).empty());  // no depth at all
}

}  // namespace
}  // namespace lchf::baselines
