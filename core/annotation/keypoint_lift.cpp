#include "annotation/keypoint_lift.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace lchf::annotation {
namespace {

struct Sample {
  double du = 0.0, dv = 0.0;  // offset from the click, pixels
  double z = 0.0;             // measured depth, mm
};

// Splits depth-sorted samples into surfaces at jumps larger than the gap.
std::vector<std::vector<Sample>> splitIntoSurfaces(std::vector<Sample> samples, const LiftOptions& options) {
  std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.z < b.z; });
  std::vector<std::vector<Sample>> surfaces;
  for (const Sample& s : samples) {
    if (surfaces.empty() || s.z - surfaces.back().back().z > options.surface_gap_mm + 0.02 * s.z) {
      surfaces.emplace_back();
    }
    surfaces.back().push_back(s);
  }
  return surfaces;
}

double medianDepth(std::vector<Sample> samples) {
  const auto mid = samples.begin() + static_cast<long>(samples.size() / 2);
  std::nth_element(samples.begin(), mid, samples.end(), [](const Sample& a, const Sample& b) { return a.z < b.z; });
  return mid->z;
}

// Least-squares plane in inverse depth, 1/z = a + b du + c dv, evaluated at the click (a).
// Samples farther than the residual bound from the plane are dropped and the plane refitted.
bool fitInverseDepthPlane(std::vector<Sample> samples, const LiftOptions& options, double* z_at_click,
                          Eigen::Vector2d* gradient, double* rmse_mm, int* used) {
  for (int round = 0; round < 3; ++round) {
    if (samples.size() < 3) return false;
    Eigen::MatrixXd a(static_cast<long>(samples.size()), 3);
    Eigen::VectorXd b(static_cast<long>(samples.size()));
    for (size_t i = 0; i < samples.size(); ++i) {
      a.row(static_cast<long>(i)) << 1.0, samples[i].du, samples[i].dv;
      b(static_cast<long>(i)) = 1.0 / samples[i].z;
    }
    const Eigen::Vector3d plane = a.colPivHouseholderQr().solve(b);
    if (!(plane(0) > 0.0)) return false;
    std::vector<Sample> kept;
    double sum_sq = 0.0;
    for (const Sample& s : samples) {
      const double inv = plane(0) + plane(1) * s.du + plane(2) * s.dv;
      const double residual = inv > 0.0 ? s.z - 1.0 / inv : 1e9;
      if (std::abs(residual) <= options.max_plane_residual_mm) {
        kept.push_back(s);
        sum_sq += residual * residual;
      }
    }
    if (kept.size() == samples.size() || round == 2) {
      *z_at_click = 1.0 / plane(0);
      // z = 1/w, so dz/du = -(dw/du) z^2.
      *gradient = -Eigen::Vector2d(plane(1), plane(2)) * (*z_at_click) * (*z_at_click);
      *rmse_mm = kept.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(kept.size()));
      *used = static_cast<int>(kept.size());
      return kept.size() >= 3;
    }
    samples = std::move(kept);
  }
  return false;
}

}  // namespace

LiftResult liftKeypoint(const cv::Mat& depth_mm, const Intrinsics& k, const Eigen::Vector2d& pixel,
                        const LiftOptions& options) {
  LiftResult result;
  if (depth_mm.empty()) {
    result.failure = "the frame has no depth image";
    return result;
  }
  if (depth_mm.type() != CV_32FC1) {
    result.failure = "depth image is not CV_32F millimetres";
    return result;
  }
  if (!pixel.allFinite() || pixel.x() < -0.5 || pixel.y() < -0.5 || pixel.x() > depth_mm.cols - 0.5 ||
      pixel.y() > depth_mm.rows - 0.5) {
    result.failure = "click is outside the image";
    return result;
  }
  const int cx = static_cast<int>(std::lround(pixel.x())), cy = static_cast<int>(std::lround(pixel.y()));
  for (int radius = options.window_radius_px; radius <= options.max_window_radius_px; radius += 2) {
    std::vector<Sample> samples;
    for (int y = std::max(0, cy - radius); y <= std::min(depth_mm.rows - 1, cy + radius); ++y) {
      const float* row = depth_mm.ptr<float>(y);
      for (int x = std::max(0, cx - radius); x <= std::min(depth_mm.cols - 1, cx + radius); ++x) {
        if (std::isfinite(row[x]) && row[x] > 0.0f) samples.push_back({x - pixel.x(), y - pixel.y(), row[x]});
      }
    }
    if (static_cast<int>(samples.size()) < options.min_samples) continue;
    // The surface under the click is the one with a sample nearest to it; ties (several
    // surfaces equally near, i.e. the click is on an edge) go to the better supported one.
    const std::vector<std::vector<Sample>> surfaces = splitIntoSurfaces(std::move(samples), options);
    const std::vector<Sample>* chosen = nullptr;
    double chosen_distance = 1e9;
    for (const auto& surface : surfaces) {
      if (static_cast<int>(surface.size()) < options.min_samples) continue;
      double nearest = 1e9;
      for (const Sample& s : surface) nearest = std::min(nearest, std::hypot(s.du, s.dv));
      if (nearest < chosen_distance - 0.5 || (nearest < chosen_distance + 0.5 && chosen != nullptr &&
                                              surface.size() > chosen->size())) {
        chosen = &surface;
        chosen_distance = nearest;
      }
    }
    if (chosen == nullptr) continue;
    if (chosen_distance > options.max_sample_distance_px) {
      result.failure = "no depth under the click (nearest measured surface is " +
                       std::to_string(chosen_distance) + " px away)";
      return result;
    }
    double z = 0.0, rmse = 0.0;
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    int used = 0;
    const double z_min = chosen->front().z, z_max = chosen->back().z;
    // A plane evaluated outside the depths it was fitted to is an extrapolation over a hole:
    // the median is the safer answer then.
    if (!fitInverseDepthPlane(*chosen, options, &z, &gradient, &rmse, &used) || z < z_min - options.surface_gap_mm ||
        z > z_max + options.surface_gap_mm) {
      z = medianDepth(*chosen);
      used = static_cast<int>(chosen->size());
      rmse = 0.0;
      gradient.setZero();
    }
    result.point_in_cam = k.backProject(pixel.x(), pixel.y(), z);
    result.depth_mm = z;
    result.plane_rmse_mm = rmse;
    result.depth_gradient = gradient;
    result.samples = used;
    return result;
  }
  result.failure = "no depth within " + std::to_string(options.max_window_radius_px) + " px of the click";
  return result;
}

}  // namespace lchf::annotation
