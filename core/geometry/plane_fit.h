#pragma once
// The dominant plane of a point set (a table top, a floor): RANSAC on point triples, then a
// least-squares refit on the inliers. Hand-written: a few hundred triples are all a table top
// needs, and PCL's SACSegmentation would bring another PCL module into the core for it.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace lchf {

struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit length
  float offset = 0.0f;                                // normal . p + offset = 0 on the plane
  size_t inliers = 0;                                 // points within the tolerance (of all given)

  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

// The plane with the most points within `tolerance_mm`, or nothing when fewer than
// `min_inlier_fraction` of the points lie on any plane found. Deterministic for a seed.
std::optional<Plane> fitDominantPlane(const std::vector<Eigen::Vector3f>& points, double tolerance_mm,
                                      uint64_t seed, double min_inlier_fraction = 0.2, int iterations = 300);

}  // namespace lchf
