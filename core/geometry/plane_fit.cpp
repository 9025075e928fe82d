#include "geometry/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace lchf {

std::optional<Plane> fitDominantPlane(const std::vector<Eigen::Vector3f>& points, double tolerance_mm, uint64_t seed,
                                      double min_inlier_fraction, int iterations) {
  if (points.size() < 3) return std::nullopt;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  // Hypotheses are counted on every third point: the count only ranks them.
  const size_t step = points.size() > 3000 ? 3 : 1;
  Plane best;
  size_t best_count = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3f& a = points[pick(rng)];
    const Eigen::Vector3f& b = points[pick(rng)];
    const Eigen::Vector3f& c = points[pick(rng)];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-3f) continue;
    n.normalize();
    const float d = -n.dot(a);
    size_t count = 0;
    for (size_t i = 0; i < points.size(); i += step) count += std::abs(n.dot(points[i]) + d) < tolerance_mm;
    if (count > best_count) best_count = count, best.normal = n, best.offset = d;
  }
  if (best_count == 0) return std::nullopt;
  // Least squares on the inliers: the centroid and the direction of least scatter.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  size_t inliers = 0;
  for (const auto& p : points) {
    if (std::abs(best.signedDistance(p)) < tolerance_mm) centroid += p.cast<double>(), ++inliers;
  }
  if (static_cast<double>(inliers) < min_inlier_fraction * static_cast<double>(points.size()) || inliers < 3) {
    return std::nullopt;
  }
  centroid /= static_cast<double>(inliers);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    if (std::abs(best.signedDistance(p)) < tolerance_mm) {
      const Eigen::Vector3d q = p.cast<double>() - centroid;
      scatter += q * q.transpose();
    }
  }
  Eigen::Vector3f n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0).cast<float>();
  if (n.dot(best.normal) < 0) n = -n;  // keep the RANSAC plane's side
  Plane refined{n.normalized(), -n.normalized().dot(centroid.cast<float>()), 0};
  for (const auto& p : points) refined.inliers += std::abs(refined.signedDistance(p)) < tolerance_mm;
  return refined;
}

}  // namespace lchf
