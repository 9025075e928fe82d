#include "annotation/registration_icp.h"

#include <Eigen/Dense>
#include <cmath>

namespace lchf::annotation {
namespace {

struct SurfaceMaps {
  cv::Mat points;   // CV_32FC3, camera frame
  cv::Mat normals;  // CV_32FC3
};

Eigen::Matrix3d expRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  return angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

RegistrationIcpResult refineRegistrationWithIcp(const std::vector<RegisteredDepth>& frames, int reference_im_id,
                                                const RegistrationIcpOptions& options) {
  RegistrationIcpResult result;
  std::vector<SurfaceMaps> maps(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    result.world_from_cam[frames[i].im_id] = frames[i].world_from_cam;
    if (!frames[i].depth_mm.empty() && frames[i].depth_mm.type() == CV_32FC1) {
      depthSurfaceMaps(frames[i].depth_mm, frames[i].intrinsics, options.normal_step_px, &maps[i].points, &maps[i].normals);
    }
  }
  for (int round = 0; round < options.rounds; ++round) {
    const std::map<int, Rigid3d> previous = result.world_from_cam;
    for (size_t i = 0; i < frames.size(); ++i) {
      const int im_id = frames[i].im_id;
      if (im_id == reference_im_id) continue;
      RegistrationIcpFrame& report = result.frames[im_id];
      report = {};
      if (maps[i].points.empty()) {
        report.failure = "no depth image";
        continue;
      }
      Rigid3d pose = previous.at(im_id);
      for (int it = 0; it < options.iterations; ++it) {
        Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
        double sum_sq = 0.0;
        int count = 0;
        for (size_t j = 0; j < frames.size(); ++j) {
          if (j == i || maps[j].points.empty()) continue;
          // The other frames at their newest poses (Gauss-Seidel): with the poses of the
          // previous round instead, 4 nudged frames needed 10 rounds instead of 3.
          const Rigid3d& world_from_cam_j = result.world_from_cam.at(frames[j].im_id);
          const Rigid3d j_from_i = world_from_cam_j.inverse() * pose;
          const Eigen::Matrix3d& world_from_j = world_from_cam_j.rotation;
          const Intrinsics& kj = frames[j].intrinsics;
          const cv::Mat& pts = maps[i].points;
          for (int y = 0; y < pts.rows; y += options.source_stride_px) {
            for (int x = 0; x < pts.cols; x += options.source_stride_px) {
              const cv::Vec3f s = pts.at<cv::Vec3f>(y, x);
              if (!std::isfinite(s[2])) continue;
              const Eigen::Vector3d p_i(s[0], s[1], s[2]);
              const Eigen::Vector3d p_j = j_from_i * p_i;
              if (p_j.z() <= 0.0) continue;
              const Eigen::Vector2d uv = kj.project(p_j);
              const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
              if (u < 0 || v < 0 || u >= maps[j].points.cols || v >= maps[j].points.rows) continue;
              const cv::Vec3f q = maps[j].points.at<cv::Vec3f>(v, u), n = maps[j].normals.at<cv::Vec3f>(v, u);
              if (!std::isfinite(n[2])) continue;
              // Residual in the world frame, where the pose of frame i is perturbed.
              const Eigen::Vector3d normal = world_from_j * Eigen::Vector3d(n[0], n[1], n[2]);
              const Eigen::Vector3d x_world = pose * p_i;
              const Eigen::Vector3d q_world = world_from_cam_j * Eigen::Vector3d(q[0], q[1], q[2]);
              const double r = normal.dot(x_world - q_world);
              if (std::abs(r) > options.max_distance_mm || (x_world - q_world).norm() > 2.0 * options.max_distance_mm) continue;
              Eigen::Matrix<double, 6, 1> jac;
              jac << x_world.cross(normal), normal;
              h += jac * jac.transpose();
              g += jac * r;
              sum_sq += r * r;
              ++count;
            }
          }
        }
        if (count < 100) {
          report.failure = "too few overlapping points (" + std::to_string(count) + ")";
          break;
        }
        const Eigen::Matrix<double, 6, 1> delta = h.ldlt().solve(-g);
        if (!delta.allFinite()) {
          report.failure = "degenerate geometry (a plane alone does not fix a pose)";
          break;
        }
        const Eigen::Matrix3d dr = expRotation(delta.head<3>());
        pose = Rigid3d(nearestRotation(dr * pose.rotation), dr * pose.translation + delta.tail<3>());
        report.rmse_mm = std::sqrt(sum_sq / count);
        report.correspondences = count;
        if (delta.norm() < 1e-7) break;
      }
      if (!report.failure.empty()) continue;
      const Rigid3d& before = previous.at(im_id);
      const Eigen::Vector3d look(0, 0, 800.0);  // the moves of the centre and of a point in view
      report.correction_mm = std::max((pose.translation - before.translation).norm(), (pose * look - before * look).norm());
      const Rigid3d& start = frames[i].world_from_cam;
      if (std::max((pose.translation - start.translation).norm(), (pose * look - start * look).norm()) >
          options.max_correction_mm) {
        report.failure = "ICP would move the frame more than " + std::to_string(options.max_correction_mm) +
                         " mm from its keypoint pose; kept";
        continue;
      }
      result.world_from_cam[im_id] = pose;
    }
  }
  return result;
}

}  // namespace lchf::annotation
