#include "synth/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lchf::synth {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

SensorOptions allOff() {
  SensorOptions s;
  s.depth_noise = s.quantisation = s.edge_dropout = s.grazing_dropout = s.random_holes = false;
  s.colour_noise_sigma = 0.0;
  s.lighting_changes = false;
  return s;
}

cv::Mat flatDepth(float z) { return cv::Mat(480, 640, CV_32F, cv::Scalar(z)); }

}  // namespace

TEST(SensorModel, AllOffLeavesDepthUntouched) {
  std::mt19937_64 rng(1);
  cv::Mat d = flatDepth(1000.0f);
  applyDepthSensorModel(allOff(), kCamera, cv::Mat(), rng, &d);
  EXPECT_EQ(cv::norm(d, flatDepth(1000.0f), cv::NORM_INF), 0.0);
}

TEST(SensorModel, NoiseGrowsWithTheSquareOfDepth) {
  SensorOptions s = allOff();
  s.depth_noise = true;
  double sigma[2];
  const float depths[2] = {1000.0f, 2000.0f};
  for (int i = 0; i < 2; ++i) {
    std::mt19937_64 rng(2);
    cv::Mat d = flatDepth(depths[i]);
    applyDepthSensorModel(s, kCamera, cv::Mat(), rng, &d);
    cv::Scalar mean, stddev;
    cv::meanStdDev(d, mean, stddev);
    sigma[i] = stddev[0];
    EXPECT_NEAR(mean[0], depths[i], 0.1);
  }
  EXPECT_NEAR(sigma[0], 1.425, 0.05);
  EXPECT_NEAR(sigma[1] / sigma[0], 4.0, 0.2);
}

TEST(SensorModel, QuantisationStepGrowsWithDepth) {
  SensorOptions s = allOff();
  s.quantisation = true;
  std::mt19937_64 rng(3);
  // A ramp of depths: the distinct output values are spaced by z^2 / (f b) / 8.
  cv::Mat d(1, 2000, CV_32F);
  for (int i = 0; i < d.cols; ++i) d.at<float>(0, i) = 990.0f + 0.01f * i;
  applyDepthSensorModel(s, {575.0, 575.0, 999.5, 0.0, 2000, 1}, cv::Mat(), rng, &d);
  std::vector<float> levels;
  for (int i = 0; i < d.cols; ++i) {
    if (levels.empty() || d.at<float>(0, i) != levels.back()) levels.push_back(d.at<float>(0, i));
  }
  ASSERT_GE(levels.size(), 2u);
  const double expected_step = 1000.0 * 1000.0 / (575.0 * 75.0) / 8.0;
  EXPECT_NEAR(levels[levels.size() - 1] - levels[levels.size() - 2], expected_step, 0.1);
}

TEST(SensorModel, EdgesGrazingAnglesHolesAndOffset) {
  std::mt19937_64 rng(4);
  // A step edge at x = 320: depth 800 left, 1000 right.
  cv::Mat d = flatDepth(1000.0f);
  d(cv::Rect(0, 0, 320, 480)).setTo(800.0f);
  SensorOptions s = allOff();
  s.edge_dropout = true;
  s.edge_dropout_probability = 1.0;
  cv::Mat edges = d.clone();
  applyDepthSensorModel(s, kCamera, cv::Mat(), rng, &edges);
  EXPECT_EQ(edges.at<float>(100, 319), 0.0f);
  EXPECT_EQ(edges.at<float>(100, 320), 0.0f);
  EXPECT_EQ(edges.at<float>(100, 200), 800.0f);

  s = allOff();
  s.grazing_dropout = true;
  cv::Mat normals(480, 640, CV_32FC3, cv::Scalar(0, 0, -1));
  // Near the image centre the view ray is about +z: a normal along x is seen edge-on there.
  normals(cv::Rect(300, 0, 40, 480)).setTo(cv::Scalar(1, 0, 0));
  cv::Mat grazing = flatDepth(1000.0f);
  applyDepthSensorModel(s, kCamera, normals, rng, &grazing);
  EXPECT_EQ(grazing.at<float>(240, 320), 0.0f);
  EXPECT_EQ(grazing.at<float>(240, 100), 1000.0f);

  s = allOff();
  s.random_holes = true;
  cv::Mat holes = flatDepth(1000.0f);
  applyDepthSensorModel(s, kCamera, cv::Mat(), rng, &holes);
  const int missing = 640 * 480 - cv::countNonZero(holes);
  EXPECT_GT(missing, 30);
  EXPECT_LT(missing, 30 * 81);

  s = allOff();
  s.lateral_offset_px = 3;
  cv::Mat shifted = d.clone();
  applyDepthSensorModel(s, kCamera, cv::Mat(), rng, &shifted);
  EXPECT_EQ(shifted.at<float>(10, 322), 800.0f);
  EXPECT_EQ(shifted.at<float>(10, 323), 1000.0f);
  EXPECT_EQ(shifted.at<float>(10, 0), 0.0f);
}

TEST(SensorModel, ColourNoiseHasTheRequestedSigma) {
  SensorOptions s = allOff();
  s.colour_noise_sigma = 3.0;
  std::mt19937_64 rng(5);
  cv::Mat c(480, 640, CV_8UC3, cv::Scalar(100, 120, 140));
  applyColourNoise(s, rng, &c);
  cv::Scalar mean, stddev;
  cv::meanStdDev(c, mean, stddev);
  EXPECT_NEAR(stddev[0], 3.0, 0.15);
  EXPECT_NEAR(mean[1], 120.0, 0.1);
}

}  // namespace lchf::synth
