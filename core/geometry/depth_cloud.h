#pragma once
// Back-projection of a depth image to a point cloud in the camera frame.
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry/camera.h"

namespace lchf {

struct ColouredCloud {
  std::vector<Eigen::Vector3f> points;           // camera frame, millimetres
  std::vector<std::array<uint8_t, 3>> colours;   // RGB, one per point (empty without colour)
  std::vector<int> pixel_index;                  // y * width + x of each point
};

// Every `stride`-th pixel with finite depth > 0. `colour_bgr` may be empty.
ColouredCloud backProjectDepth(const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                               const cv::Mat& colour_bgr = cv::Mat(), int stride = 1);

}  // namespace lchf
