#include "render/rasterizer.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lchf {
namespace {

const Intrinsics kCamera{500.0, 500.0, 319.5, 239.5, 640, 480};

}  // namespace

TEST(Rasterizer, BoxFacingCameraHasExactDepthAndNoCracks) {
  const ObjectModel box = test::makeBox(100, 100, 100);
  const RenderInstance inst{&box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 1000})};
  RenderOptions options;
  options.want_normals = true;
  const RenderResult r = render(kCamera, {inst}, options);
  // Front face at z = 950 spans x, y in [-50, 50]: pixels u in 319.5 +- 500*50/950.
  const double half = 500.0 * 50.0 / 950.0;
  int covered = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const bool inside = std::abs(u - 319.5) < half - 0.01 && std::abs(v - 239.5) < half - 0.01;
      const bool outside = std::abs(u - 319.5) > half + 0.01 || std::abs(v - 239.5) > half + 0.01;
      const float d = r.depth_mm.at<float>(v, u);
      if (inside) {
        EXPECT_NEAR(d, 950.0f, 1e-3) << u << "," << v;
        EXPECT_EQ(r.instance_id.at<uint16_t>(v, u), 1);
        ++covered;
      }
      if (outside) {
        EXPECT_EQ(d, 0.0f);
      }
    }
  }
  EXPECT_GT(covered, 2500);
  // The front face normal points at the camera.
  const cv::Vec3f n = r.normals.at<cv::Vec3f>(240, 320);
  EXPECT_LT(n[2], -0.5f);  // smooth corner normals are averaged; the flat one is exactly -z
  options.smooth_normals = false;
  const RenderResult flat = render(kCamera, {inst}, options);
  EXPECT_NEAR(flat.normals.at<cv::Vec3f>(240, 320)[2], -1.0f, 1e-5);
}

TEST(Rasterizer, NearerInstanceOccludesFarther) {
  const ObjectModel box = test::makeBox(100, 100, 100);
  const std::vector<RenderInstance> instances = {
      {&box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 1500})},
      {&box, Rigid3d(Eigen::Matrix3d::Identity(), {20, 0, 800})}};
  const RenderResult r = render(kCamera, instances);
  EXPECT_EQ(r.instance_id.at<uint16_t>(240, 330), 2);
  EXPECT_NEAR(r.depth_mm.at<float>(240, 330), 750.0f, 1e-3);
}

TEST(Rasterizer, NearPlaneClipsGeometryBehindIt) {
  const ObjectModel box = test::makeBox(400, 400, 400);
  RenderOptions options;
  options.near_mm = 100.0;
  // The box spans z in [-100, 300]: its front half is behind the near plane.
  const RenderResult r = render(kCamera, {{&box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 100})}}, options);
  const float d = r.depth_mm.at<float>(240, 320);
  EXPECT_NEAR(d, 300.0f, 1e-3);  // we see the back face from inside
}

}  // namespace lchf
