#include "annotation/fused_cloud.h"

#include <cmath>
#include <limits>

#include "geometry/depth_cloud.h"

namespace lchf::annotation {

std::vector<Eigen::Vector3f> fuseRegisteredClouds(const std::vector<RegisteredDepth>& frames, int stride_px) {
  std::vector<Eigen::Vector3f> fused;
  for (const RegisteredDepth& f : frames) {
    if (f.depth_mm.empty() || f.depth_mm.type() != CV_32FC1) continue;
    const ColouredCloud cloud = backProjectDepth(f.depth_mm, f.intrinsics, cv::Mat(), stride_px);
    const Eigen::Matrix3f r = f.world_from_cam.rotation.cast<float>();
    const Eigen::Vector3f t = f.world_from_cam.translation.cast<float>();
    fused.reserve(fused.size() + cloud.points.size());
    for (const auto& p : cloud.points) fused.push_back(r * p + t);
  }
  return fused;
}

void depthSurfaceMaps(const cv::Mat& d, const Intrinsics& k, int step, cv::Mat* points_out, cv::Mat* normals_out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(d.size(), CV_32FC3, cv::Scalar::all(nan)), normals(d.size(), CV_32FC3, cv::Scalar::all(nan));
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const float z = d.at<float>(y, x);
      if (z > 0.0f && std::isfinite(z)) {
        const Eigen::Vector3d p = k.backProject(x, y, z);
        points.at<cv::Vec3f>(y, x) = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
      }
    }
  }
  for (int y = step; y < d.rows - step; ++y) {
    for (int x = step; x < d.cols - step; ++x) {
      const cv::Vec3f c = points.at<cv::Vec3f>(y, x);
      const cv::Vec3f l = points.at<cv::Vec3f>(y, x - step), r = points.at<cv::Vec3f>(y, x + step);
      const cv::Vec3f u = points.at<cv::Vec3f>(y - step, x), b = points.at<cv::Vec3f>(y + step, x);
      if (!std::isfinite(c[2]) || !std::isfinite(l[2]) || !std::isfinite(r[2]) || !std::isfinite(u[2]) ||
          !std::isfinite(b[2])) {
        continue;
      }
      const float jump = 0.05f * c[2];  // a depth edge, not a surface
      if (std::abs(l[2] - c[2]) > jump || std::abs(r[2] - c[2]) > jump || std::abs(u[2] - c[2]) > jump ||
          std::abs(b[2] - c[2]) > jump) {
        continue;
      }
      const Eigen::Vector3f dx(r[0] - l[0], r[1] - l[1], r[2] - l[2]), dy(b[0] - u[0], b[1] - u[1], b[2] - u[2]);
      Eigen::Vector3f n = dx.cross(dy);
      if (n.norm() < 1e-6f) continue;
      n.normalize();
      if (n.dot(Eigen::Vector3f(c[0], c[1], c[2])) > 0.0f) n = -n;
      normals.at<cv::Vec3f>(y, x) = cv::Vec3f(n.x(), n.y(), n.z());
    }
  }
  *points_out = points;
  *normals_out = normals;
}

OrientedCloud fuseRegisteredOrientedClouds(const std::vector<RegisteredDepth>& frames, int stride_px, int normal_step_px) {
  OrientedCloud fused;
  stride_px = std::max(1, stride_px);
  for (const RegisteredDepth& f : frames) {
    if (f.depth_mm.empty() || f.depth_mm.type() != CV_32FC1) continue;
    cv::Mat points, normals;
    depthSurfaceMaps(f.depth_mm, f.intrinsics, normal_step_px, &points, &normals);
    const Eigen::Matrix3f r = f.world_from_cam.rotation.cast<float>();
    const Eigen::Vector3f t = f.world_from_cam.translation.cast<float>();
    for (int y = 0; y < points.rows; y += stride_px) {
      for (int x = 0; x < points.cols; x += stride_px) {
        const cv::Vec3f n = normals.at<cv::Vec3f>(y, x);
        if (!std::isfinite(n[2])) continue;
        const cv::Vec3f p = points.at<cv::Vec3f>(y, x);
        fused.points.push_back(r * Eigen::Vector3f(p[0], p[1], p[2]) + t);
        fused.normals.push_back(r * Eigen::Vector3f(n[0], n[1], n[2]));
      }
    }
  }
  return fused;
}

OrientedCloud cropToInstance(const OrientedCloud& cloud, const Eigen::Vector3f& bbox_min, const Eigen::Vector3f& bbox_size,
                             const Rigid3d& world_from_model, double margin_mm) {
  const Rigid3d model_from_world = world_from_model.inverse();
  const Eigen::Matrix3f r = model_from_world.rotation.cast<float>();
  const Eigen::Vector3f t = model_from_world.translation.cast<float>();
  const Eigen::Vector3f lo = bbox_min.array() - static_cast<float>(margin_mm);
  const Eigen::Vector3f hi = (bbox_min + bbox_size).array() + static_cast<float>(margin_mm);
  OrientedCloud out;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f m = r * cloud.points[i] + t;
    if ((m.array() >= lo.array()).all() && (m.array() <= hi.array()).all()) {
      out.points.push_back(cloud.points[i]);
      out.normals.push_back(cloud.normals[i]);
    }
  }
  return out;
}

std::vector<Eigen::Vector3f> cropToInstance(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Vector3f& bbox_min,
                                            const Eigen::Vector3f& bbox_size, const Rigid3d& world_from_model,
                                            double margin_mm) {
  const Rigid3d model_from_world = world_from_model.inverse();
  const Eigen::Matrix3f r = model_from_world.rotation.cast<float>();
  const Eigen::Vector3f t = model_from_world.translation.cast<float>();
  const Eigen::Vector3f lo = bbox_min.array() - static_cast<float>(margin_mm);
  const Eigen::Vector3f hi = (bbox_min + bbox_size).array() + static_cast<float>(margin_mm);
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : cloud) {
    const Eigen::Vector3f m = r * p + t;
    if ((m.array() >= lo.array()).all() && (m.array() <= hi.array()).all()) out.push_back(p);
  }
  return out;
}

}  // namespace lchf::annotation
