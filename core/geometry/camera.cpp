#include "geometry/camera.h"

namespace lchf {

Eigen::Matrix3d Intrinsics::matrix() const {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

Intrinsics Intrinsics::fromMatrix(const Eigen::Matrix3d& k, int width, int height) {
  Intrinsics intrinsics;
  intrinsics.fx = k(0, 0);
  intrinsics.fy = k(1, 1);
  intrinsics.cx = k(0, 2);
  intrinsics.cy = k(1, 2);
  intrinsics.width = width;
  intrinsics.height = height;
  return intrinsics;
}

}  // namespace lchf
