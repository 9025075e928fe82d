#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace lchf {

cv::Vec3b paletteColour(int index) {
  const double hue = std::fmod(0.12 + index * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Vec3b objectColour(const std::vector<int>& object_ids, int obj_id) {
  return paletteColour(static_cast<int>(std::find(object_ids.begin(), object_ids.end(), obj_id) - object_ids.begin()));
}

cv::Mat blendInstances(const cv::Mat& bgr, const cv::Mat& instance_id,
                       const std::vector<cv::Vec3b>& colours, const std::vector<bool>& visible,
                       double alpha) {
  CV_Assert(bgr.type() == CV_8UC3 && instance_id.type() == CV_16U && bgr.size() == instance_id.size());
  cv::Mat out = bgr.clone();
  auto shown = [&](int id) {
    const size_t k = static_cast<size_t>(id - 1);
    return id > 0 && k < colours.size() && (k >= visible.size() || visible[k]);
  };
  for (int y = 0; y < out.rows; ++y) {
    const uint16_t* ids = instance_id.ptr<uint16_t>(y);
    cv::Vec3b* px = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x) {
      const int id = ids[x];
      if (!shown(id)) continue;
      const cv::Vec3b c = colours[id - 1];
      const bool edge = (x == 0 || ids[x - 1] != id) || (x + 1 == out.cols || ids[x + 1] != id) ||
                        (y == 0 || instance_id.at<uint16_t>(y - 1, x) != id) ||
                        (y + 1 == out.rows || instance_id.at<uint16_t>(y + 1, x) != id);
      for (int ch = 0; ch < 3; ++ch) {
        px[x][ch] = edge ? c[ch] : cv::saturate_cast<uint8_t>((1.0 - alpha) * px[x][ch] + alpha * c[ch]);
      }
    }
  }
  return out;
}

std::pair<double, double> robustDepthRange(const cv::Mat& depth_mm) {
  std::vector<float> values;
  values.reserve(depth_mm.total() / 4);
  for (int y = 0; y < depth_mm.rows; y += 2) {
    const float* row = depth_mm.ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; x += 2) {
      if (row[x] > 0.0f && std::isfinite(row[x])) values.push_back(row[x]);
    }
  }
  if (values.empty()) return {0.0, 1.0};
  auto at = [&](double q) {
    const size_t i = static_cast<size_t>(q * (values.size() - 1));
    std::nth_element(values.begin(), values.begin() + i, values.end());
    return static_cast<double>(values[i]);
  };
  const double lo = at(0.02), hi = at(0.98);
  return {lo, hi > lo ? hi : lo + 1.0};
}

cv::Mat colouriseDepth(const cv::Mat& depth_mm, double min_mm, double max_mm) {
  CV_Assert(depth_mm.type() == CV_32FC1);
  cv::Mat scaled(depth_mm.size(), CV_8UC1), valid;
  const double scale = 255.0 / std::max(1e-6, max_mm - min_mm);
  depth_mm.convertTo(scaled, CV_8U, scale, -min_mm * scale);
  cv::Mat out;
  cv::applyColorMap(scaled, out, cv::COLORMAP_TURBO);
  cv::compare(depth_mm, 0.0f, valid, cv::CMP_GT);
  out.setTo(cv::Scalar(0, 0, 0), ~valid);
  return out;
}

}  // namespace lchf
