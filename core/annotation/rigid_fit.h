#pragma once
// Least-squares rigid fit between corresponding 3D points (Eigen::umeyama without scale), with
// RANSAC for the wrong correspondences a human inevitably clicks.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf::annotation {

struct RigidFitOptions {
  double inlier_threshold_mm = 10.0;  // a pair is an inlier when its residual is below this
  int ransac_iterations = 1000;       // random triples; all triples are tried when there are fewer
  uint64_t seed = 1;                  // the RANSAC sampling is deterministic for a seed
  // Point sets whose spread (largest singular value of the centred points, in mm rms) is below
  // this are coincident; whose second singular value is below it are collinear. Either leaves
  // a rotation undetermined.
  double min_spread_mm = 2.0;
  bool use_ransac = true;  // false: plain least squares over all pairs
};

struct RigidFitResult {
  Rigid3d target_from_source;
  std::vector<int> inliers;  // indices of the pairs used in the final least-squares fit
  double rmse_mm = 0.0;      // of the inliers
  std::string failure;       // empty on success

  bool ok() const { return failure.empty(); }
};

// Empty when `points` determine a rotation; otherwise says why not (too few, coincident,
// collinear), with the measured spread.
std::string degeneracyOf(const std::vector<Eigen::Vector3d>& points, double min_spread_mm);

// Plain least squares, no checks: the rigid transform minimising sum |target - T source|^2.
Rigid3d leastSquaresRigid(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target);

// target ~ target_from_source * source for >= 3 pairs. Never throws: mismatched sizes, too few
// pairs, degenerate sets and "no consensus" are reported in `failure`.
RigidFitResult fitRigid(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                        const RigidFitOptions& options = {});

}  // namespace lchf::annotation
