#pragma once
// The localisation's kernels, tabulated: the mean shift and the rotation density evaluate them
// millions of times per frame, where exp() and acos() dominated (internal to the detector).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace lchf::detector::detail {

// Whether two rotations are within `angle` of each other: quaternionAngle(a, b) <= angle
// without the acos (|a . b| = cos(half the angle)); the localisation asks this millions of
// times per frame.
inline bool withinAngle(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b, double cos_half_angle) {
  return std::abs(static_cast<double>(a.dot(b))) >= cos_half_angle;
}

// The rotation kernel exp(-0.5 (angle / sigma)^2) as a function of |a . b|, tabulated: the
// rotation density of a peak sums it over all pairs of its votes (90,000 per peak), where
// acos and exp dominated the localisation's time.
class RotationKernel {
 public:
  explicit RotationKernel(double sigma) : table_(kBins + 1) {
    for (int i = 0; i <= kBins; ++i) {
      const double angle = 2.0 * std::acos(std::min(1.0, static_cast<double>(i) / kBins));
      table_[i] = static_cast<float>(std::exp(-0.5 * (angle / sigma) * (angle / sigma)));
    }
  }
  float operator()(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) const {
    const float x = std::min(1.0f, std::abs(a.dot(b))) * kBins;
    const int i = std::min(kBins - 1, static_cast<int>(x));
    const float f = x - static_cast<float>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kBins = 8192;
  std::vector<float> table_;
};

// The mean shift kernel exp(-d^2 / 2h^2) as a function of d^2 / h^2, tabulated and cut at 4h
// (where it is 3e-4): 30 iterations over thousands of votes per peak called exp() 15 million
// times a frame.
class TranslationKernel {
 public:
  TranslationKernel() : table_(kBins + 1) {
    for (int i = 0; i <= kBins; ++i) table_[i] = static_cast<float>(std::exp(-0.5 * kMax * i / kBins));
  }
  float operator()(float d2_over_h2) const {
    if (!(d2_over_h2 < kMax)) return 0.0f;
    const float x = d2_over_h2 * (kBins / kMax);
    const int i = static_cast<int>(x);
    return table_[i] + (x - static_cast<float>(i)) * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kBins = 4096;
  static constexpr float kMax = 16.0f;
  std::vector<float> table_;
};

}  // namespace lchf::detector::detail
