#include "geometry/depth_cloud.h"

#include <cmath>

namespace lchf {

ColouredCloud backProjectDepth(const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                               const cv::Mat& colour_bgr, int stride) {
  CV_Assert(depth_mm.type() == CV_32FC1);
  const bool with_colour = !colour_bgr.empty() && colour_bgr.size() == depth_mm.size() &&
                           colour_bgr.type() == CV_8UC3;
  ColouredCloud cloud;
  stride = std::max(1, stride);
  for (int y = 0; y < depth_mm.rows; y += stride) {
    const float* row = depth_mm.ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; x += stride) {
      const float z = row[x];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      cloud.points.push_back(intrinsics.backProject(x, y, z).cast<float>());
      cloud.pixel_index.push_back(y * depth_mm.cols + x);
      if (with_colour) {
        const cv::Vec3b bgr = colour_bgr.at<cv::Vec3b>(y, x);
        cloud.colours.push_back({bgr[2], bgr[1], bgr[0]});
      }
    }
  }
  return cloud;
}

}  // namespace lchf
