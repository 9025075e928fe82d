#include "lchf/vote_peaks.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "geometry/quaternions.h"

namespace lchf::detector::detail {

double peakDepth(const cv::Mat& raw_mass, const cv::Mat& z_map, cv::Point peak, double vote_sigma_px) {
  const double sigma = std::max(0.3, vote_sigma_px);
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  double mass = 0.0, depth = 0.0;
  for (int y = std::max(0, peak.y - r); y <= std::min(z_map.rows - 1, peak.y + r); ++y) {
    for (int x = std::max(0, peak.x - r); x <= std::min(z_map.cols - 1, peak.x + r); ++x) {
      const double w = std::exp(-0.5 * ((x - peak.x) * (x - peak.x) + (y - peak.y) * (y - peak.y)) / (sigma * sigma));
      mass += w * raw_mass.at<float>(y, x), depth += w * z_map.at<float>(y, x);
    }
  }
  return mass > 0.0 ? depth / mass : 0.0;
}

std::vector<MapPeak> mapPeaks(const cv::Mat& vote_map, const cv::Mat& raw_mass, const cv::Mat& z_map, int max_peaks,
                              double half_diameter_mm, double fx, double vote_sigma_px, cv::Mat* scratch) {
  std::vector<MapPeak> peaks;
  cv::Mat& remaining = *scratch;
  vote_map.copyTo(remaining);
  // The maximum of each row, refreshed only for the rows a suppression disc touched: the
  // same peaks as a minMaxLoc of the whole map per peak, at a fraction of the reads.
  std::vector<float> row_max(remaining.rows);
  std::vector<int> row_arg(remaining.rows);
  auto refresh = [&](int y) {
    const float* r = remaining.ptr<float>(y);
    const float* best = std::max_element(r, r + remaining.cols);
    row_max[y] = *best, row_arg[y] = static_cast<int>(best - r);
  };
  for (int y = 0; y < remaining.rows; ++y) refresh(y);
  for (int n = 0; n < max_peaks; ++n) {
    const int y = static_cast<int>(std::max_element(row_max.begin(), row_max.end()) - row_max.begin());
    if (!(row_max[y] > 0.0f)) break;
    MapPeak p;
    p.mass = row_max[y];
    p.pixel = {row_arg[y], y};
    p.radius_px = half_diameter_mm * fx / std::max(50.0, peakDepth(raw_mass, z_map, p.pixel, vote_sigma_px));
    const int r = static_cast<int>(std::ceil(p.radius_px));
    cv::circle(remaining, p.pixel, r, cv::Scalar(0), cv::FILLED);
    for (int yy = std::max(0, y - r - 1); yy <= std::min(remaining.rows - 1, y + r + 1); ++yy) refresh(yy);
    peaks.push_back(p);
  }
  return peaks;
}

std::vector<Eigen::Quaternionf> rotationModes(const std::vector<VoteRef>& support, int wanted, const RotationKernel& kernel,
                                              double cos_half_sigma, std::mt19937_64& rng) {
  std::vector<VoteRef> sample = support;
  if (sample.size() > 300) {
    std::shuffle(sample.begin(), sample.end(), rng);
    sample.resize(300);
  }
  std::vector<double> density(sample.size(), 0.0);
  for (size_t i = 0; i < sample.size(); ++i) {
    double sum = 0.0;
    for (const VoteRef& v : sample) sum += v.weight * kernel(sample[i]->rotation, v->rotation);
    density[i] = sum;
  }
  std::vector<Eigen::Quaternionf> modes;
  std::vector<bool> taken(sample.size(), false);
  while (static_cast<int>(modes.size()) < wanted) {
    int best = -1;
    for (size_t i = 0; i < sample.size(); ++i)
      if (!taken[i] && (best < 0 || density[i] > density[best])) best = static_cast<int>(i);
    if (best < 0) break;
    const Eigen::Quaternionf ref = sample[best]->rotation;
    QuaternionMean mode(ref);
    for (const VoteRef& v : support) {
      if (withinAngle(ref, v->rotation, cos_half_sigma)) mode.add(v->rotation, v.weight);
    }
    modes.push_back(mode.mean());
    for (size_t i = 0; i < sample.size(); ++i) taken[i] = taken[i] || withinAngle(ref, sample[i]->rotation, cos_half_sigma);
  }
  return modes;
}

}  // namespace lchf::detector::detail
