#include "lchf/modalities.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

int bitIndex(uint8_t b) {
  for (int i = 0; i < kBins; ++i)
    if (b == (1 << i)) return i;
  return -1;
}

}  // namespace

TEST(Modalities, EdgeOrientationsFallInTheirBins) {
  // A half-plane edge through the image centre at angle a: its gradient is perpendicular.
  for (int k = 0; k < 16; ++k) {
    // Gradient directions 5 degrees off each bin centre (bin edges are 11.25 degrees away).
    const double edge_angle = k * M_PI / 8.0 + 5.0 * M_PI / 180.0 - M_PI / 2.0;
    cv::Mat img(480, 640, CV_8UC3, cv::Scalar(30, 30, 30));
    const double gx = -std::sin(edge_angle), gy = std::cos(edge_angle);  // gradient direction
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x)
        if ((x - 320) * gx + (y - 240) * gy > 0) img.at<cv::Vec3b>(y, x) = cv::Vec3b(200, 200, 200);
    const Modalities m = computeModalities(img, cv::Mat(), kCamera);
    const int expected = gradientBin(std::atan2(gy, gx));
    // Sample on the edge, away from the image border.
    const int x = 320 + static_cast<int>(std::lround(60 * std::cos(edge_angle)));
    const int y = 240 + static_cast<int>(std::lround(60 * std::sin(edge_angle)));
    const int got = bitIndex(m.gradient.at<uint8_t>(y, x));
    EXPECT_EQ(got, expected) << "edge at " << edge_angle * 180 / M_PI << " deg";
    EXPECT_EQ(m.gradient.at<uint8_t>(50, 50), 0);  // flat regions carry no label
  }
  // Opposite gradients are the same bin (180-degree range).
  EXPECT_EQ(gradientBin(0.3), gradientBin(0.3 + M_PI));
  EXPECT_EQ(gradientBin(0.0), 0);
  EXPECT_EQ(gradientBin(M_PI / 2), 4);
}

// The per-pixel binning without atan2 gives the bins of the definition on every direction
// (3600 around the circle, at three magnitudes), except within 1e-4 rad of a bin boundary.
TEST(Modalities, FastGradientBinsEqualTheDefinition) {
  const double boundary = M_PI / 16.0;
  int checked = 0;
  for (int i = 0; i < 3600; ++i) {
    const double a = -M_PI + 2.0 * M_PI * i / 3600.0 + 1e-5;
    const double to_boundary = std::remainder(a - boundary, M_PI / 8.0);
    if (std::abs(to_boundary) < 1e-4) continue;
    for (double magnitude : {1.0, 40.0, 900.0}) {
      const float gx = static_cast<float>(magnitude * std::cos(a)), gy = static_cast<float>(magnitude * std::sin(a));
      ASSERT_EQ(gradientBinOf(gx, gy), gradientBin(std::atan2(gy, gx))) << a * 180 / M_PI << " deg";
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(gradientBinOf(-5.0f, 0.0f), gradientBin(M_PI));  // the fold's edge: pointing left is bin 0
}

TEST(Modalities, PlaneNormalsFallInTheBinOfTheirDirection) {
  ObjectModel plane;
  plane.vertices = {{-2000, -2000, 0}, {2000, -2000, 0}, {2000, 2000, 0}, {-2000, 2000, 0}};
  plane.faces = {{0, 1, 2}, {0, 2, 3}};
  for (int k = 0; k < kBins; ++k) {
    // Tilt the plane so its normal (towards the camera) is the k-th cone direction.
    const cv::Vec3f d = normalDirections()[k];
    const Eigen::Vector3d target(d[0], d[1], d[2]);
    const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, -1), target).toRotationMatrix();
    // The model's +z normal must face the camera: flip so that R * (0, 0, 1) = target.
    const Eigen::Matrix3d rot = r * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const RenderResult out = render(kCamera, {{&plane, Rigid3d(rot, {0, 0, 1000})}});
    cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
    const Modalities m = computeModalities(colour, out.depth_mm, kCamera);
    EXPECT_EQ(bitIndex(m.normal.at<uint8_t>(240, 320)), k);
  }
}

TEST(Modalities, SpreadingOrsLabelsOverTheNeighbourhood) {
  cv::Mat img(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(img, cv::Rect(50, 0, 50, 100), cv::Scalar(255, 255, 255), cv::FILLED);
  ModalityOptions options;
  options.spread_t = 4;
  const Modalities m = computeModalities(img, cv::Mat(), {100, 100, 49.5, 49.5, 100, 100}, options);
  const uint8_t label = m.gradient.at<uint8_t>(50, 50) | m.gradient.at<uint8_t>(50, 49);
  ASSERT_NE(label, 0);
  EXPECT_EQ(m.gradient_spread.at<uint8_t>(50, 47) & label, label);  // within T/2 of the edge
  EXPECT_EQ(m.gradient_spread.at<uint8_t>(50, 40), 0);
}

TEST(Modalities, ResponseTableIsCosineOfTheBestLabel) {
  const ResponseTable& t = responseTable();
  EXPECT_FLOAT_EQ(t.gradient[3][1 << 3], 1.0f);
  EXPECT_FLOAT_EQ(t.gradient[0][1 << 4], 0.0f);    // 90 degrees apart
  EXPECT_FLOAT_EQ(t.gradient[0][1 << 7], 0.25f);   // neighbours, across the wrap
  EXPECT_FLOAT_EQ(t.gradient[0][1 << 2], 0.0f);    // two bins apart
  EXPECT_FLOAT_EQ(t.gradient[2][(1 << 2) | (1 << 6)], 1.0f);  // the best of several
  EXPECT_FLOAT_EQ(t.gradient[2][0], 0.0f);
  EXPECT_FLOAT_EQ(t.normal[5][1 << 5], 1.0f);
  EXPECT_FLOAT_EQ(t.normal[0][1 << 4], 0.0f);
  // Averaged over single random labels: low, so unrelated patches score low.
  double mean = 0.0;
  for (int j = 0; j < kBins; ++j) mean += t.gradient[0][1 << j] / kBins;
  EXPECT_NEAR(mean, 1.5 / 8.0, 1e-6);
}


// The verification's labels at every second pixel are the full labels there, and nothing
// elsewhere: on a shaded box over a noisy background (gradients and normals everywhere), on a
// crop of odd size and offset, as the verification cuts them.
TEST(Modalities, LabelsEveryNthPixelAreTheFullLabelsThere) {
  const ObjectModel box = test::makeBox(120, 80, 60);
  RenderOptions options;
  options.want_colour = true;
  const RenderResult out = render(kCamera, {{&box, test::poseAt(box, test::awkwardRotation(), {15, -10, 600})}}, options);
  cv::Mat colour(480, 640, CV_8UC3);
  cv::randu(colour, cv::Scalar::all(0), cv::Scalar::all(255));
  out.colour.copyTo(colour, out.depth_mm > 0.0f);
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(900.0f));
  out.depth_mm.copyTo(depth, out.depth_mm > 0.0f);
  const cv::Rect crop = (out.drawn + cv::Size(7, 5) - cv::Point(3, 2)) & cv::Rect(0, 0, 640, 480);
  Intrinsics kc = kCamera;
  kc.cx -= crop.x, kc.cy -= crop.y, kc.width = crop.width, kc.height = crop.height;
  const Modalities full = computeModalities(colour(crop).clone(), depth(crop).clone(), kc, {}, false);
  for (int every : {2, 3}) {
    const Modalities some = computeLabelsEvery(colour(crop).clone(), depth(crop).clone(), kc, {}, every);
    long gradients = 0, normals = 0, mismatches = 0, outside = 0;
    for (int y = 0; y < crop.height; ++y) {
      for (int x = 0; x < crop.width; ++x) {
        const uint8_t g = some.gradient.at<uint8_t>(y, x), n = some.normal.at<uint8_t>(y, x);
        if (x % every == 0 && y % every == 0) {
          mismatches += g != full.gradient.at<uint8_t>(y, x) || n != full.normal.at<uint8_t>(y, x);
          gradients += g != 0, normals += n != 0;
        } else {
          outside += g != 0 || n != 0;
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << every;
    EXPECT_EQ(outside, 0) << every;
    EXPECT_GT(gradients, 100) << every;
    EXPECT_GT(normals, 100) << every;
  }
}

}  // namespace lchf::detector
