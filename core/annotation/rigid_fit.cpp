#include "annotation/rigid_fit.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace lchf::annotation {
namespace {

Eigen::Matrix3Xd toMatrix(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices) {
  Eigen::Matrix3Xd m(3, static_cast<long>(indices.size()));
  for (size_t i = 0; i < indices.size(); ++i) m.col(static_cast<long>(i)) = points[static_cast<size_t>(indices[i])];
  return m;
}

std::vector<int> allIndices(size_t n) {
  std::vector<int> indices(n);
  for (size_t i = 0; i < n; ++i) indices[i] = static_cast<int>(i);
  return indices;
}

Rigid3d fitIndices(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                   const std::vector<int>& indices) {
  const Eigen::Matrix4d m = Eigen::umeyama(toMatrix(source, indices), toMatrix(target, indices), false);
  return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()};
}

std::vector<Eigen::Vector3d> subset(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices) {
  std::vector<Eigen::Vector3d> out;
  for (int i : indices) out.push_back(points[static_cast<size_t>(i)]);
  return out;
}

}  // namespace

std::string degeneracyOf(const std::vector<Eigen::Vector3d>& points, double min_spread_mm) {
  if (points.size() < 3) return "need at least 3 points, got " + std::to_string(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  scatter /= static_cast<double>(points.size());
  // Square roots of the eigenvalues (ascending) = rms extent along the principal axes, in mm.
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues().cwiseMax(0.0).cwiseSqrt();
  if (spread(2) < min_spread_mm) {
    return "points coincide (spread " + std::to_string(spread(2)) + " mm)";
  }
  if (spread(1) < min_spread_mm) {
    return "points are collinear (spread across the line " + std::to_string(spread(1)) + " mm)";
  }
  return "";
}

Rigid3d leastSquaresRigid(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target) {
  return fitIndices(source, target, allIndices(source.size()));
}

RigidFitResult fitRigid(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                        const RigidFitOptions& options) {
  RigidFitResult result;
  if (source.size() != target.size()) {
    result.failure = "different numbers of source and target points (" + std::to_string(source.size()) + " and " +
                     std::to_string(target.size()) + ")";
    return result;
  }
  for (size_t i = 0; i < source.size(); ++i) {
    if (!source[i].allFinite() || !target[i].allFinite()) {
      result.failure = "point pair " + std::to_string(i) + " is not finite";
      return result;
    }
  }
  if (std::string why = degeneracyOf(source, options.min_spread_mm); !why.empty()) {
    result.failure = "source " + why;
    return result;
  }
  if (std::string why = degeneracyOf(target, options.min_spread_mm); !why.empty()) {
    result.failure = "target " + why;
    return result;
  }
  const size_t n = source.size();
  const double threshold_sq = options.inlier_threshold_mm * options.inlier_threshold_mm;
  auto inliersOf = [&](const Rigid3d& t, double* cost) {
    std::vector<int> inliers;
    *cost = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double e2 = (target[i] - t * source[i]).squaredNorm();
      if (e2 < threshold_sq) inliers.push_back(static_cast<int>(i));
      *cost += std::min(e2, threshold_sq);  // MSAC: ties in the count are broken by fit quality
    }
    return inliers;
  };

  std::vector<int> best = allIndices(n);
  if (options.use_ransac && n > 3) {
    double best_cost = 1e300;
    best.clear();
    auto tryTriple = [&](int a, int b, int c) {
      const std::vector<int> triple{a, b, c};
      if (!degeneracyOf(subset(source, triple), options.min_spread_mm).empty()) return;
      double cost = 0.0;
      std::vector<int> inliers = inliersOf(fitIndices(source, target, triple), &cost);
      if (inliers.size() > best.size() || (inliers.size() == best.size() && cost < best_cost)) {
        best = std::move(inliers);
        best_cost = cost;
      }
    };
    const double triples = static_cast<double>(n) * static_cast<double>(n - 1) * static_cast<double>(n - 2) / 6.0;
    if (triples <= options.ransac_iterations) {
      // Few pairs (the usual case for clicked points): every triple, no randomness at all.
      for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b)
          for (size_t c = b + 1; c < n; ++c) tryTriple(static_cast<int>(a), static_cast<int>(b), static_cast<int>(c));
    } else {
      std::mt19937_64 rng(options.seed);
      std::uniform_int_distribution<int> pick(0, static_cast<int>(n) - 1);
      for (int it = 0; it < options.ransac_iterations; ++it) {
        const int a = pick(rng), b = pick(rng), c = pick(rng);
        if (a != b && b != c && a != c) tryTriple(a, b, c);
      }
    }
    if (best.size() < 3) {
      result.failure = "no three pairs agree within " + std::to_string(options.inlier_threshold_mm) + " mm";
      return result;
    }
    // Least squares on the consensus, then once more on the inliers of that fit.
    double cost = 0.0;
    std::vector<int> refined = inliersOf(fitIndices(source, target, best), &cost);
    if (refined.size() >= best.size()) best = std::move(refined);
  }
  if (std::string why = degeneracyOf(subset(source, best), options.min_spread_mm); !why.empty()) {
    result.failure = "inliers: " + why;
    return result;
  }
  result.target_from_source = fitIndices(source, target, best);
  double sum_sq = 0.0;
  for (int i : best) {
    sum_sq += (target[static_cast<size_t>(i)] - result.target_from_source * source[static_cast<size_t>(i)]).squaredNorm();
  }
  result.rmse_mm = std::sqrt(sum_sq / static_cast<double>(best.size()));
  result.inliers = std::move(best);
  return result;
}

}  // namespace lchf::annotation
