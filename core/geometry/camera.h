#pragma once
// Pinhole intrinsics in the OpenCV convention: x right, y down, z forward; pixel (u, v) with
// integer coordinates at pixel centres, u = fx * x / z + cx. This is the convention of BOP's
// cam_K and of cv::projectPoints.
#include <Eigen/Core>

namespace lchf {

struct Intrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;  // 0 when unknown (BOP's scene_camera.json does not store them)

  Eigen::Matrix3d matrix() const;
  static Intrinsics fromMatrix(const Eigen::Matrix3d& k, int width, int height);

  Eigen::Vector2d project(const Eigen::Vector3d& point_in_cam) const {
    return {fx * point_in_cam.x() / point_in_cam.z() + cx,
            fy * point_in_cam.y() / point_in_cam.z() + cy};
  }
  // The point at depth z (millimetres along the optical axis) seen at pixel (u, v).
  Eigen::Vector3d backProject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  bool operator==(const Intrinsics&) const = default;
};

}  // namespace lchf
