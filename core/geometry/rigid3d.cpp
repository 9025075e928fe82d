#include "geometry/rigid3d.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace lchf {

Eigen::Matrix4d Rigid3d::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

bool RotationCheck::isRotation(double tolerance) const {
  return std::isfinite(orthogonality_error) && orthogonality_error <= tolerance &&
         std::abs(determinant - 1.0) <= 3.0 * tolerance;
}

RotationCheck checkRotation(const Eigen::Matrix3d& m) {
  RotationCheck check;
  check.orthogonality_error = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  check.determinant = m.determinant();
  return check;
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

double rotationAngleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace lchf
