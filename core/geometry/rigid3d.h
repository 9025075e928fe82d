#pragma once
// A rigid transform named by the frames it maps between: `b_from_a` maps a point expressed in
// frame a to frame b, x_in_b = R * x_in_a + t (COLMAP's convention). Compose as
// c_from_a = c_from_b * b_from_a, so the names cancel like fractions.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lchf {

struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // millimetres

  Rigid3d() = default;
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  Rigid3d operator*(const Rigid3d& b_from_a) const {
    return {rotation * b_from_a.rotation, rotation * b_from_a.translation + translation};
  }
  Rigid3d inverse() const {
    const Eigen::Matrix3d rt = rotation.transpose();
    return {rt, -(rt * translation)};
  }
  Eigen::Matrix4d matrix() const;
};

// How far `m` is from a rotation: max |R^T R - I| entry, and the determinant.
struct RotationCheck {
  double orthogonality_error = 0.0;
  double determinant = 0.0;
  bool isRotation(double tolerance) const;
};
RotationCheck checkRotation(const Eigen::Matrix3d& m);

// Tolerance on max |R^T R - I| for rotations read from files. Real BOP annotations need it this
// loose: LM-O scene 2 image 1050 stores a rotation off by 1.4e-3. A scaled, sheared or mirrored
// matrix is far outside it.
inline constexpr double kStoredRotationTolerance = 1e-2;

// The nearest rotation (SVD projection). Used after reading rotations stored with a few digits.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m);

// Angle of the relative rotation a^T b, in degrees.
double rotationAngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace lchf
