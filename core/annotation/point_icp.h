#pragma once
// Point-to-point ICP (PCL) between two point sets, for refining a frame pair's relative pose on
// their depth clouds and an instance's pose on the scene points near it.
#include <Eigen/Core>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"

namespace lchf::annotation {

struct PointIcpOptions {
  // Coarse to fine: one ICP run per distance, each starting where the previous ended.
  std::vector<double> max_correspondence_mm = {20.0, 8.0, 4.0};
  int max_iterations = 40;
  double inlier_distance_mm = 5.0;  // for the reported inlier fraction
};

struct PointIcpResult {
  Rigid3d target_from_source;
  double rmse_mm = -1.0;          // of correspondences within the last distance; -1 if ICP did not run
  double inlier_fraction = 0.0;   // source points within inlier_distance_mm of a target point
  bool converged = false;
  std::string failure;            // empty on success

  bool ok() const { return failure.empty(); }
};

// Aligns `source` (moved by `initial_target_from_source`) to `target`. Needs 10 points in each.
// With `target_normals` (one per target point) the error is point-to-plane: a surface can then
// slide along itself, so a nearly symmetric object (a cup, whose small handle alone fixes the
// rotation about its axis) is not held back by its body, which holds point-to-point short of
// the true turn (docs/annotation.md).
PointIcpResult alignPoints(const std::vector<Eigen::Vector3f>& source, const std::vector<Eigen::Vector3f>& target,
                           const Rigid3d& initial_target_from_source, const PointIcpOptions& options = {},
                           const std::vector<Eigen::Vector3f>* target_normals = nullptr);

// Refines the relative pose of two frames on their depth clouds (every `stride_px`-th pixel),
// point-to-plane against frame a's surface: cam_a_from_cam_b from a keypoint estimate.
PointIcpResult refineFramePairWithIcp(const cv::Mat& depth_a_mm, const Intrinsics& intrinsics_a,
                                      const cv::Mat& depth_b_mm, const Intrinsics& intrinsics_b,
                                      const Rigid3d& initial_cam_a_from_cam_b, int stride_px = 4,
                                      const PointIcpOptions& options = {});

}  // namespace lchf::annotation
