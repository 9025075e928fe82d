#pragma once
// Image I/O with the checks the BOP format implies: colour is 8-bit, depth is a single-channel
// 16-bit PNG scaled to millimetres by depth_scale, masks are 8-bit single-channel.
#include <filesystem>
#include <opencv2/core.hpp>

namespace lchf {

// 8-bit BGR (grey and BGRA are converted). kMissingFile, kBadImage (unreadable, 16-bit, ...).
cv::Mat readColourImage(const std::filesystem::path& path);
// CV_32F millimetres (0 = no measurement) = stored uint16 * depth_scale.
cv::Mat readDepthImage(const std::filesystem::path& path, double depth_scale);
// CV_8U, 0 or 255.
cv::Mat readMaskImage(const std::filesystem::path& path);

// Atomic writers. Depth: CV_32F mm -> uint16 round(mm / depth_scale); kInvalidValue if a value
// does not fit 16 bits or is NaN.
void writeColourImage(const std::filesystem::path& path, const cv::Mat& bgr);
void writeDepthImage(const std::filesystem::path& path, const cv::Mat& depth_mm, double depth_scale);
void writeMaskImage(const std::filesystem::path& path, const cv::Mat& mask);

// Throws kBadImage unless `image` is width x height (when those are non-zero).
void requireImageSize(const std::filesystem::path& path, const cv::Mat& image, int width, int height);

}  // namespace lchf
