#include "synth/sensor_model.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace lchf::synth {

void applyDepthSensorModel(const SensorOptions& s, const Intrinsics& k, const cv::Mat& normals,
                           std::mt19937_64& rng, cv::Mat* depth_mm) {
  cv::Mat& d = *depth_mm;
  CV_Assert(d.type() == CV_32FC1);
  const cv::Mat clean = d.clone();  // edges and angles are judged on the clean geometry
  std::normal_distribution<float> unit(0.0f, 1.0f);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double cos_grazing = std::cos(s.grazing_angle_deg * M_PI / 180.0);
  const double fb = k.fx * s.baseline_mm;
  for (int y = 0; y < d.rows; ++y) {
    float* row = d.ptr<float>(y);
    const float* c = clean.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x) {
      if (!(c[x] > 0.0f)) continue;
      if (s.edge_dropout) {
        bool edge = false;
        const int dx[4] = {-1, 1, 0, 0}, dy[4] = {0, 0, -1, 1};
        for (int n = 0; n < 4 && !edge; ++n) {
          const int xx = x + dx[n], yy = y + dy[n];
          if (xx < 0 || yy < 0 || xx >= d.cols || yy >= d.rows) continue;
          const float other = clean.at<float>(yy, xx);
          edge = !(other > 0.0f) || std::abs(other - c[x]) > s.edge_jump_mm;
        }
        if (edge && uniform(rng) < s.edge_dropout_probability) {
          row[x] = 0.0f;
          continue;
        }
      }
      if (s.grazing_dropout && !normals.empty()) {
        const cv::Vec3f n = normals.at<cv::Vec3f>(y, x);
        const Eigen::Vector3d view = Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0).normalized();
        if (std::abs(n[0] * view.x() + n[1] * view.y() + n[2] * view.z()) < cos_grazing) {
          row[x] = 0.0f;
          continue;
        }
      }
      double z = row[x];
      if (s.depth_noise) z += s.noise_at_1m_mm * (z / 1000.0) * (z / 1000.0) * unit(rng);
      if (s.quantisation && z > 0.0) {
        const double disparity = std::round(fb / z * s.disparity_subpixel) / s.disparity_subpixel;
        z = disparity > 0.0 ? fb / disparity : 0.0;
      }
      row[x] = z > 0.0 ? static_cast<float>(z) : 0.0f;
    }
  }
  if (s.random_holes) {
    std::uniform_int_distribution<int> ux(0, d.cols - 1), uy(0, d.rows - 1), ur(1, std::max(1, s.hole_max_radius_px));
    for (int i = 0; i < s.holes_per_frame; ++i) {
      const cv::Point centre(ux(rng), uy(rng));
      cv::circle(d, centre, ur(rng), cv::Scalar(0.0), cv::FILLED);
    }
  }
  if (s.lateral_offset_px != 0) {
    cv::Mat shifted = cv::Mat::zeros(d.size(), d.type());
    const int o = s.lateral_offset_px;
    const cv::Rect src(std::max(0, -o), 0, d.cols - std::abs(o), d.rows);
    const cv::Rect dst(std::max(0, o), 0, d.cols - std::abs(o), d.rows);
    d(src).copyTo(shifted(dst));
    d = shifted;
  }
}

void applyColourNoise(const SensorOptions& s, std::mt19937_64& rng, cv::Mat* bgr) {
  if (s.colour_noise_sigma <= 0.0) return;
  std::normal_distribution<float> unit(0.0f, 1.0f);
  const float sigma = static_cast<float>(s.colour_noise_sigma);
  for (int y = 0; y < bgr->rows; ++y) {
    cv::Vec3b* row = bgr->ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr->cols; ++x)
      for (int c = 0; c < 3; ++c) row[x][c] = cv::saturate_cast<uint8_t>(row[x][c] + sigma * unit(rng));
  }
}

}  // namespace lchf::synth
