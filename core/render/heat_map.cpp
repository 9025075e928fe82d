#include "render/heat_map.h"

#include <opencv2/imgproc.hpp>

namespace lchf {

cv::Mat colouriseHeat(const cv::Mat& values, double max_value) {
  CV_Assert(values.type() == CV_32FC1);
  cv::Mat scaled;
  values.convertTo(scaled, CV_8U, max_value > 0 ? 255.0 / max_value : 0.0);
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_INFERNO);
  return coloured;
}

cv::Mat blendOver(const cv::Mat& base, const cv::Mat& overlay, double alpha) {
  CV_Assert(base.type() == CV_8UC3 && overlay.type() == CV_8UC3 && base.size() == overlay.size());
  cv::Mat out;
  cv::addWeighted(overlay, alpha, base, 1.0 - alpha, 0.0, out);
  return out;
}

double mapMaximum(const cv::Mat& values) {
  if (values.empty()) return 0.0;
  double vmax = 0.0;
  cv::minMaxLoc(values, nullptr, &vmax);
  return std::max(0.0, vmax);
}

}  // namespace lchf
