#include "lchf/modalities.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

namespace lchf::detector {

std::string ModalityOptions::validate() const {
  if (!(gradient_threshold >= 0.0)) return "gradient_threshold: must be >= 0";
  if (normal_step_px < 1 || normal_step_px > 10) return "normal_step_px: must be 1 to 10";
  if (!(normal_max_jump_mm > 0.0)) return "normal_max_jump_mm: must be positive";
  if (spread_t < 1 || spread_t > 16) return "spread_t: must be 1 to 16";
  return "";
}

int gradientBin(double angle_rad) {
  // Fold to [0, pi): opposite gradient directions are the same edge (dark-on-light or
  // light-on-dark), then 8 bins of 22.5 degrees centred on multiples of 22.5.
  double a = std::fmod(angle_rad, M_PI);
  if (a < 0) a += M_PI;
  return static_cast<int>(std::floor(a / (M_PI / kBins) + 0.5)) % kBins;
}

const std::array<cv::Vec3f, kBins>& normalDirections() {
  static const std::array<cv::Vec3f, kBins> dirs = [] {
    std::array<cv::Vec3f, kBins> d;
    const float s = std::sin(float(M_PI) / 4), c = std::cos(float(M_PI) / 4);  // 45-degree cone
    for (int i = 0; i < kBins; ++i) {
      const float a = 2.0f * float(M_PI) * i / kBins;
      d[i] = cv::Vec3f(s * std::cos(a), s * std::sin(a), -c);
    }
    return d;
  }();
  return dirs;
}

int normalBin(const cv::Vec3f& n) {
  const auto& dirs = normalDirections();
  int best = 0;
  float best_dot = -2.0f;
  for (int i = 0; i < kBins; ++i) {
    const float d = n.dot(dirs[i]);
    if (d > best_dot) best_dot = d, best = i;
  }
  return best;
}

const ResponseTable& responseTable() {
  static const ResponseTable table = [] {
    ResponseTable t{};
    for (int bin = 0; bin < kBins; ++bin) {
      for (int byte = 0; byte < 256; ++byte) {
        float best = 0.0f;
        for (int j = 0; j < kBins; ++j) {
          if (!(byte & (1 << j))) continue;
          // Bins are circular for both modalities: gradients over 180 degrees, normals
          // around the cone.
          const int d = std::min((bin - j + kBins) % kBins, (j - bin + kBins) % kBins);
          best = std::max(best, d == 0 ? 1.0f : d == 1 ? 0.25f : 0.0f);
        }
        t.gradient[bin][byte] = best;
        t.normal[bin][byte] = best;
      }
    }
    return t;
  }();
  return table;
}

namespace {

// gradientBinOf() without the atan2: the direction is folded into the upper half plane
// (opposite directions are the same edge) and compared with the 8 bin boundaries at
// 11.25 + 22.5 k degrees by the sign of a cross product.
struct GradientBinner {
  float cos_b[kBins], sin_b[kBins];
  GradientBinner() {
    for (int b = 0; b < kBins; ++b) {
      const double a = (b + 0.5) * M_PI / kBins;
      cos_b[b] = static_cast<float>(std::cos(a)), sin_b[b] = static_cast<float>(std::sin(a));
    }
  }
  int operator()(float gx, float gy) const {
    if (gy < 0.0f) gx = -gx, gy = -gy;
    int passed = 0;
    for (int b = 0; b < kBins; ++b) passed += cos_b[b] * gy - sin_b[b] * gx > 0.0f;
    return passed % kBins;
  }
};

const GradientBinner& gradientBinner() {
  static const GradientBinner binner;
  return binner;
}

// The labels at pixels (x, y) with x and y multiples of `every` (1: all of them); 0 elsewhere.
cv::Mat quantiseGradients(const cv::Mat& bgr, double threshold, int every = 1) {
  cv::Mat smooth;
  cv::GaussianBlur(bgr, smooth, cv::Size(5, 5), 0);
  cv::Mat dx, dy;
  cv::Sobel(smooth, dx, CV_32F, 1, 0, 3);
  cv::Sobel(smooth, dy, CV_32F, 0, 1, 3);
  cv::Mat raw = cv::Mat::zeros(bgr.size(), CV_8U);  // bin + 1, 0 = none
  const float t2 = static_cast<float>(threshold * threshold);
  const GradientBinner& binner = gradientBinner();
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3f* gx = dx.ptr<cv::Vec3f>(y);
    const cv::Vec3f* gy = dy.ptr<cv::Vec3f>(y);
    uint8_t* out = raw.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      int best = 0;
      float best_m = -1.0f;
      for (int c = 0; c < 3; ++c) {
        const float m = gx[x][c] * gx[x][c] + gy[x][c] * gy[x][c];
        if (m > best_m) best_m = m, best = c;
      }
      if (best_m < t2) continue;
      out[x] = static_cast<uint8_t>(1 + binner(gx[x][best], gy[x][best]));
    }
  }
  // 3x3 vote: keep the label at least 5 of the 9 neighbours share (LINEMOD's rule).
  cv::Mat voted = cv::Mat::zeros(bgr.size(), CV_8U);
  const int first = every == 1 ? 1 : every;  // the first multiple of `every` from 1
  for (int y = first; y + 1 < bgr.rows; y += every) {
    const uint8_t* rows[3] = {raw.ptr<uint8_t>(y - 1), raw.ptr<uint8_t>(y), raw.ptr<uint8_t>(y + 1)};
    uint8_t* out = voted.ptr<uint8_t>(y);
    for (int x = first; x + 1 < bgr.cols; x += every) {
      if (rows[1][x] == 0) continue;
      int counts[kBins + 1] = {0};
      for (const uint8_t* r : rows) ++counts[r[x - 1]], ++counts[r[x]], ++counts[r[x + 1]];
      for (int b = 1; b <= kBins; ++b) {
        if (counts[b] >= 5) out[x] = static_cast<uint8_t>(1 << (b - 1));
      }
    }
  }
  return voted;
}

cv::Mat quantiseNormals(const cv::Mat& depth, const Intrinsics& k, int step, double max_jump, int every = 1) {
  cv::Mat out = cv::Mat::zeros(depth.size(), CV_8U);
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy), jump = static_cast<float>(max_jump);
  auto point = [&](int x, int y, float z) { return cv::Vec3f((static_cast<float>(x) - cx) * z * ifx, (static_cast<float>(y) - cy) * z * ify, z); };
  // Rows in parallel (the normals are the larger half of the modalities' time).
  // With `every` > 1, the rows and columns from the first multiple of `every` at or after `step`.
  const int first = (step + every - 1) / every * every;
  tbb::parallel_for(tbb::blocked_range<int>(step, std::max(step, depth.rows - step), 16), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y != range.end(); ++y) {
      if (y % every != 0) continue;
      const float* row = depth.ptr<float>(y);
      const float* up = depth.ptr<float>(y - step);
      const float* down = depth.ptr<float>(y + step);
      uint8_t* o = out.ptr<uint8_t>(y);
      for (int x = first; x + step < depth.cols; x += every) {
        const float z = row[x];
        if (!(z > 0.0f)) continue;
        const float zl = row[x - step], zr = row[x + step], zu = up[x], zd = down[x];
        if (!(zl > 0 && zr > 0 && zu > 0 && zd > 0)) continue;
        if (std::abs(zl - z) > jump || std::abs(zr - z) > jump || std::abs(zu - z) > jump || std::abs(zd - z) > jump) continue;
        cv::Vec3f n = (point(x + step, y, zr) - point(x - step, y, zl)).cross(point(x, y + step, zd) - point(x, y - step, zu));
        if (!(n.dot(n) > 0.0f)) continue;
        // Not normalised: the nearest bin direction and the side facing the camera do not
        // depend on the length.
        if (n.dot(point(x, y, z)) > 0.0f) n = -n;  // towards the camera
        o[x] = static_cast<uint8_t>(1 << normalBin(n));
      }
    }
  });
  return out;
}

// OR over the T x T block centred on each pixel: the bit-parallel "spreading" of LINEMOD.
cv::Mat spread(const cv::Mat& labels, int t) {
  const int lo = -(t / 2), hi = lo + t - 1;
  const int cols = labels.cols;
  cv::Mat rows = cv::Mat::zeros(labels.size(), CV_8U), out = cv::Mat::zeros(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const uint8_t* in = labels.ptr<uint8_t>(y);
    uint8_t* r = rows.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      uint8_t v = 0;
      const int from = std::max(0, x + lo), to = std::min(cols - 1, x + hi);
      for (int xx = from; xx <= to; ++xx) v |= in[xx];
      r[x] = v;
    }
  }
  for (int y = 0; y < labels.rows; ++y) {
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int d = lo; d <= hi; ++d) {
      const int yy = y + d;
      if (yy < 0 || yy >= labels.rows) continue;
      const uint8_t* r = rows.ptr<uint8_t>(yy);
      for (int x = 0; x < cols; ++x) o[x] |= r[x];
    }
  }
  return out;
}

}  // namespace

int gradientBinOf(float gx, float gy) { return gradientBinner()(gx, gy); }

Modalities computeLabelsEvery(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& k,
                              const ModalityOptions& options, int every) {
  CV_Assert(bgr.type() == CV_8UC3 && every >= 1);
  CV_Assert(depth_mm.empty() || (depth_mm.type() == CV_32FC1 && depth_mm.size() == bgr.size()));
  Modalities m;
  // One after the other: the verification calls this from its own parallel loop, on crops.
  m.gradient = quantiseGradients(bgr, options.gradient_threshold, every);
  m.normal = depth_mm.empty() ? cv::Mat::zeros(bgr.size(), CV_8U)
                              : quantiseNormals(depth_mm, k, options.normal_step_px, options.normal_max_jump_mm, every);
  m.depth_mm = depth_mm;
  m.colour = bgr;
  return m;
}

Modalities computeModalities(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& k,
                             const ModalityOptions& options, bool with_spreads) {
  CV_Assert(bgr.type() == CV_8UC3);
  CV_Assert(depth_mm.empty() || (depth_mm.type() == CV_32FC1 && depth_mm.size() == bgr.size()));
  Modalities m;
  // The two modalities are independent: one core each.
  tbb::parallel_invoke(
      [&] {
        m.gradient = quantiseGradients(bgr, options.gradient_threshold);
        if (with_spreads) m.gradient_spread = spread(m.gradient, options.spread_t);
      },
      [&] {
        m.normal = depth_mm.empty() ? cv::Mat::zeros(bgr.size(), CV_8U)
                                    : quantiseNormals(depth_mm, k, options.normal_step_px, options.normal_max_jump_mm);
        if (with_spreads) m.normal_spread = spread(m.normal, options.spread_t);
      });
  m.depth_mm = depth_mm;
  m.colour = bgr;
  return m;
}

}  // namespace lchf::detector
