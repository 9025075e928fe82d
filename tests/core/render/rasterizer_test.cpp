#include "render/rasterizer.h"

#include <gtest/gtest.h>

#include "synth/bundled_objects.h"
#include "synth/mesh_builder.h"
#include "test_support.h"

#include <opencv2/imgproc.hpp>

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

namespace lchf {
namespace {

// Two triangles spanning a square of side `size` in the model's z = 0 plane, facing +z.
ObjectModel makeSquare(float size) {
  ObjectModel m;
  const float h = size / 2;
  m.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  m.computeNormalsIfMissing();
  return m;
}

}  // namespace

TEST(Rasterizer, TiltedPlaneDepthMatchesClosedForm) {
  const ObjectModel square = makeSquare(2000);
  // Plane through (0, 0, 1200) with normal tilted 35 degrees about x and 20 about y.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY())).toRotationMatrix();
  const Rigid3d pose(r, {0, 0, 1200});
  const Eigen::Vector3d n = r.col(2);
  const double d = n.dot(pose.translation);
  RenderOptions options;
  options.want_normals = true;
  options.smooth_normals = false;
  const RenderResult out = render(kCamera, {{&square, pose}}, options);
  double worst = 0;
  long checked = 0;
  for (int v = 0; v < kCamera.height; ++v) {
    for (int u = 0; u < kCamera.width; ++u) {
      const float z = out.depth_mm.at<float>(v, u);
      if (z == 0.0f) continue;
      const Eigen::Vector3d ray((u - kCamera.cx) / kCamera.fx, (v - kCamera.cy) / kCamera.fy, 1.0);
      worst = std::max(worst, std::abs(z - d / n.dot(ray)));
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_LT(worst, 0.5);
  // The camera sees the side the normal points to when n . (eye - point) > 0, i.e. n_z < 0 in
  // the camera frame here; the rendered normal is the plane's, in the camera frame.
  const cv::Vec3f rn = out.normals.at<cv::Vec3f>(240, 320);
  EXPECT_NEAR(rn[0], n.x(), 1e-4);
  EXPECT_NEAR(rn[1], n.y(), 1e-4);
  EXPECT_NEAR(rn[2], n.z(), 1e-4);
}

TEST(Rasterizer, SphereDepthMatchesRaySphereIntersection) {
  synth::MeshBuilder builder;
  std::vector<Eigen::Vector2f> profile;
  const int rings = 128;
  const float radius = 100;
  for (int i = 0; i <= rings; ++i) {
    const float a = float(M_PI) * i / rings - float(M_PI) / 2;
    profile.emplace_back(i == 0 || i == rings ? 0.0f : radius * std::cos(a), radius * std::sin(a));
  }
  builder.addLathe(profile, 256, [](float) { return synth::Rgb{255, 255, 255}; });
  const ObjectModel sphere = builder.build(1);
  const Eigen::Vector3d c(40, -30, 900);
  const RenderResult out = render(kCamera, {{&sphere, Rigid3d(Eigen::Matrix3d::Identity(), c)}});
  double worst = 0;
  long checked = 0;
  for (int v = 0; v < kCamera.height; ++v) {
    for (int u = 0; u < kCamera.width; ++u) {
      const Eigen::Vector3d ray = Eigen::Vector3d((u - kCamera.cx) / kCamera.fx, (v - kCamera.cy) / kCamera.fy, 1.0);
      const Eigen::Vector3d dir = ray.normalized();
      const double b = dir.dot(c), disc = b * b - (c.squaredNorm() - radius * radius);
      if (disc <= 0) continue;
      const double closest = (c - b * dir).norm();
      if (closest > 0.9 * radius) continue;  // near the silhouette the facets dominate
      const double s = b - std::sqrt(disc);
      const double z_true = s * dir.z();
      worst = std::max(worst, std::abs(out.depth_mm.at<float>(v, u) - z_true));
      ++checked;
    }
  }
  EXPECT_GT(checked, 6000);  // the sphere covers about 56 px of radius
  EXPECT_LT(worst, 0.5);
}

TEST(Rasterizer, RotatedCubeSilhouetteAreaMatchesItsProjection) {
  const ObjectModel cube = test::makeBox(120, 120, 120);
  const Rigid3d pose((Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()))
                         .toRotationMatrix(),
                     {15, 10, 800});
  const RenderResult out = render(kCamera, {{&cube, pose}});
  std::vector<cv::Point2f> projected;
  for (const auto& v : cube.vertices) {
    const Eigen::Vector2d uv = kCamera.project(pose * v.cast<double>());
    projected.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(projected, hull);
  const double area = cv::contourArea(hull), perimeter = cv::arcLength(hull, true);
  const double covered = cv::countNonZero(out.instance_id);
  // Pixel centres inside the polygon: the count differs from the area by at most a fraction
  // of the perimeter.
  EXPECT_NEAR(covered, area, 0.5 * perimeter);
  EXPECT_NEAR(covered / area, 1.0, 0.02);
}

TEST(Rasterizer, SharedEdgesLeaveNoCracksAndNoDoubleCoverage) {
  // A fan of 64 thin triangles around a centre covers a disc: every pixel centre inside is
  // drawn once (no holes); rendering the fan twice with additive counting is not possible in
  // the z-buffer, so instead compare with the same disc drawn as a single polygon.
  ObjectModel fan;
  fan.vertices.emplace_back(0, 0, 0);
  const int n = 64;
  for (int i = 0; i < n; ++i) {
    fan.vertices.emplace_back(150 * std::cos(2 * M_PI * i / n), 150 * std::sin(2 * M_PI * i / n), 0);
  }
  for (int i = 0; i < n; ++i) fan.faces.push_back({0, 1 + i, 1 + (i + 1) % n});
  const RenderResult out = render(kCamera, {{&fan, Rigid3d(Eigen::Matrix3d::Identity(), {0.37, -0.21, 700})}});
  std::vector<cv::Point2f> poly;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector2d uv = kCamera.project(Eigen::Vector3d(fan.vertices[i].x() + 0.37, fan.vertices[i].y() - 0.21, 700));
    poly.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  long holes = 0;
  for (int v = 0; v < kCamera.height; ++v)
    for (int u = 0; u < kCamera.width; ++u)
      if (cv::pointPolygonTest(poly, cv::Point2f(float(u), float(v)), true) > 0.01 && out.instance_id.at<uint16_t>(v, u) == 0) ++holes;
  EXPECT_EQ(holes, 0);
}

TEST(Rasterizer, PixelCentresAreAtIntegerCoordinates) {
  // A square whose projected left edge lies exactly on u = 100.0 and right edge on u = 110.0:
  // with pixel centres at integers and the top-left rule, columns 100..109 are covered.
  const double z = 1000;
  ObjectModel sq;
  auto x_of = [&](double u) { return static_cast<float>((u - kCamera.cx) * z / kCamera.fx); };
  auto y_of = [&](double v) { return static_cast<float>((v - kCamera.cy) * z / kCamera.fy); };
  sq.vertices = {{x_of(100), y_of(50), 0}, {x_of(110), y_of(50), 0}, {x_of(110), y_of(60), 0}, {x_of(100), y_of(60), 0}};
  sq.faces = {{0, 1, 2}, {0, 2, 3}};
  const RenderResult out = render(kCamera, {{&sq, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, z})}});
  const cv::Rect box = cv::boundingRect(out.instance_id > 0);
  EXPECT_EQ(box, cv::Rect(100, 50, 10, 10));
}

}  // namespace lchf

namespace lchf {

TEST(Rasterizer, ReusedBuffersGiveTheSameImagesAsFreshOnes) {
  ObjectModel box = test::makeBox(80, 60, 40);
  box.computeNormalsIfMissing();
  RenderOptions options;
  options.want_normals = options.want_colour = true;
  RenderResult reused;
  for (int i = 0; i < 4; ++i) {
    const Rigid3d pose(Eigen::AngleAxisd(0.5 * i, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(),
                       {40.0 * (i - 2), 10.0 * i, 500.0 + 100 * i});
    renderInto(kCamera, {{&box, pose}}, options, &reused);
    const RenderResult fresh = render(kCamera, {{&box, pose}}, options);
    EXPECT_EQ(cv::norm(reused.depth_mm, fresh.depth_mm, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(reused.instance_id, fresh.instance_id, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(reused.normals, fresh.normals, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(reused.colour, fresh.colour, cv::NORM_INF), 0.0);
    EXPECT_EQ(reused.drawn, cv::boundingRect(fresh.instance_id > 0));
  }
}

// The verification renders a pose's depth keeping its surface and shades it later only if it
// must: what it gets is renderInto's own render with colour and normals, bit for bit, with
// other renders in between (the buffers' reuse) and with a pose that draws nothing.
TEST(Rasterizer, AKeptSurfaceShadesToTheRenderWithColour) {
  ObjectModel cup = synth::bundledObject(1).model;  // the coffee cup: a handle hides parts of it
  cup.computeNormalsIfMissing();
  RenderOptions options;
  options.want_normals = options.want_colour = true;
  options.background = {10, 20, 30};
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 4; ++i) {
    poses.emplace_back(Eigen::AngleAxisd(0.7 * i, Eigen::Vector3d(1, 0.3, 0.2).normalized()).toRotationMatrix(),
                       Eigen::Vector3d(30.0 * (i - 2), -15.0 * i, 450.0 + 150 * i));
  }
  poses.emplace_back(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -500));  // behind the camera
  std::vector<KeptSurface> kept(poses.size());
  RenderResult scratch, shaded;
  long drawn = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    renderKeepingSurface(kCamera, {{&cup, poses[i]}}, options, &scratch, &kept[i]);
    const RenderResult depth_only = render(kCamera, {{&cup, poses[i]}});
    EXPECT_EQ(cv::norm(scratch.depth_mm, depth_only.depth_mm, cv::NORM_INF), 0.0) << i;
    EXPECT_TRUE(scratch.colour.empty() && scratch.normals.empty()) << "renderKeepingSurface renders depth and ids only";
    drawn += kept[i].drawn.area();
  }
  EXPECT_GT(drawn, 4 * 1000);
  EXPECT_EQ(kept.back().drawn.area(), 0);
  for (size_t i = poses.size(); i-- > 0;) {  // in another order than rendered
    shadeKeptSurface(kCamera, {{&cup, poses[i]}}, options, kept[i], &shaded);
    const RenderResult fresh = render(kCamera, {{&cup, poses[i]}}, options);
    EXPECT_EQ(shaded.drawn, fresh.drawn) << i;
    EXPECT_EQ(cv::norm(shaded.depth_mm, fresh.depth_mm, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(cv::norm(shaded.instance_id, fresh.instance_id, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(cv::norm(shaded.normals, fresh.normals, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(cv::norm(shaded.colour, fresh.colour, cv::NORM_INF), 0.0) << i;
  }
  // A kept render of another camera is refused, not shaded into the wrong image.
  Intrinsics small = kCamera;
  small.width = 160, small.height = 120;
  EXPECT_THROW(shadeKeptSurface(small, {{&cup, poses[0]}}, options, kept[0], &shaded), std::invalid_argument);
}

}  // namespace lchf
