#pragma once
// Small rotation helpers shared by forest training and inference.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lchf {

// The angle of the rotation between a and b, in radians (q and -q are the same rotation).
inline double quaternionAngle(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs(static_cast<double>(a.dot(b)))));
}

// Weighted mean of rotations near `reference`: quaternions sign-aligned to the reference,
// summed and normalised (accurate for rotations within a few tens of degrees of each other).
class QuaternionMean {
 public:
  explicit QuaternionMean(const Eigen::Quaternionf& reference) : reference_(reference) {}
  void add(const Eigen::Quaternionf& q, float weight = 1.0f) {
    const Eigen::Vector4f c = q.coeffs().dot(reference_.coeffs()) < 0.0f ? Eigen::Vector4f(-q.coeffs()) : q.coeffs();
    sum_ += weight * c;
  }
  // The reference itself when nothing (or only zero weight) was added.
  Eigen::Quaternionf mean() const {
    Eigen::Quaternionf out;
    out.coeffs() = sum_.norm() > 0.0f ? Eigen::Vector4f(sum_.normalized()) : reference_.coeffs();
    return out;
  }

 private:
  Eigen::Quaternionf reference_;
  Eigen::Vector4f sum_ = Eigen::Vector4f::Zero();
};

}  // namespace lchf
