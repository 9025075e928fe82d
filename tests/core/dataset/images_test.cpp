#include "dataset/images.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "test_support.h"

namespace lchf {

TEST(Images, DepthRoundTripAppliesDepthScale) {
  test::TempDir dir;
  cv::Mat depth(4, 5, CV_32F, cv::Scalar(0));
  depth.at<float>(1, 2) = 812.5f;
  depth.at<float>(3, 4) = 3000.0f;
  writeDepthImage(dir / "d.png", depth, 0.1);
  const cv::Mat raw = cv::imread((dir / "d.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(1, 2), 8125);
  const cv::Mat back = readDepthImage(dir / "d.png", 0.1);
  EXPECT_NEAR(back.at<float>(1, 2), 812.5f, 1e-3);
  EXPECT_NEAR(back.at<float>(3, 4), 3000.0f, 1e-3);
  EXPECT_EQ(back.at<float>(0, 0), 0.0f);
}

TEST(Images, WrongTypesAreErrors) {
  test::TempDir dir;
  cv::imwrite((dir / "rgb16.png").string(), cv::Mat(4, 4, CV_16UC3, cv::Scalar(1, 2, 3)));
  EXPECT_DATA_ERROR(readColourImage(dir / "rgb16.png"), ErrorKind::kBadImage, "rgb16.png");
  cv::imwrite((dir / "depth8.png").string(), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)));
  EXPECT_DATA_ERROR(readDepthImage(dir / "depth8.png", 1.0), ErrorKind::kBadImage, "must be single-channel 16-bit");
  test::writeText(dir / "corrupt.png", "\x89PNG\r\n\x1a\n garbage");
  EXPECT_DATA_ERROR(readColourImage(dir / "corrupt.png"), ErrorKind::kBadImage, "corrupt.png");
  EXPECT_DATA_ERROR(readMaskImage(dir / "nothing.png"), ErrorKind::kMissingFile, "nothing.png");
  cv::Mat bad(2, 2, CV_32F, cv::Scalar(std::nanf("")));
  EXPECT_DATA_ERROR(writeDepthImage(dir / "nan.png", bad, 1.0), ErrorKind::kInvalidValue, "nan.png");
  EXPECT_FALSE(std::filesystem::exists(dir / "nan.png"));
  EXPECT_DATA_ERROR(writeDepthImage(dir / "far.png", cv::Mat(2, 2, CV_32F, cv::Scalar(70000.0)), 1.0),
                    ErrorKind::kInvalidValue, "does not fit 16 bits");
  EXPECT_DATA_ERROR(requireImageSize(dir / "x.png", cv::Mat(4, 4, CV_8UC1), 640, 480), ErrorKind::kBadImage,
                    "expected 640x480");
}

TEST(Images, GreyColourIsConvertedToBgr) {
  test::TempDir dir;
  cv::imwrite((dir / "g.png").string(), cv::Mat(3, 3, CV_8UC1, cv::Scalar(77)));
  const cv::Mat bgr = readColourImage(dir / "g.png");
  EXPECT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
}

}  // namespace lchf
