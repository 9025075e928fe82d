#pragma once
// Placing an object instance in the scene. Instances live in the world frame (world_from_model)
// and are seen in every registered frame as cam_from_model = cam_from_world * world_from_model.
// Placement: from model-to-scene point pairs (rigid fit), from image points (PnP), then ICP on
// the scene points near the instance, over one frame or over the fused cloud of all frames.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "annotation/fused_cloud.h"
#include "annotation/point_icp.h"
#include "annotation/rigid_fit.h"
#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::annotation {

inline Rigid3d camFromModel(const Rigid3d& world_from_cam, const Rigid3d& world_from_model) {
  return world_from_cam.inverse() * world_from_model;
}

struct PlacementResult {
  Rigid3d world_from_model;
  std::vector<int> inliers;  // of the given pairs / image points
  double rmse = 0.0;         // mm for point pairs, px for PnP
  std::string failure;       // empty on success

  bool ok() const { return failure.empty(); }
};

// >= 3 points picked on the model (model frame) and the same points picked in the scene (world
// frame, e.g. on the fused cloud).
PlacementResult placeFromPointPairs(const std::vector<Eigen::Vector3d>& model_points,
                                    const std::vector<Eigen::Vector3d>& scene_points_in_world,
                                    const RigidFitOptions& options = {});

struct PnpOptions {
  double reprojection_threshold_px = 4.0;
  int iterations = 500;
  double confidence = 0.999;
};

// >= 4 model points and where they are seen in one frame, with that frame's real intrinsics
// (cv::solvePnPRansac, no distortion: BOP images are undistorted).
PlacementResult placeFromImagePoints(const std::vector<Eigen::Vector3d>& model_points,
                                     const std::vector<Eigen::Vector2d>& pixels, const Intrinsics& intrinsics,
                                     const Rigid3d& world_from_cam, const PnpOptions& options = {});

struct InstanceIcpOptions {
  PointIcpOptions icp;
  double crop_margin_mm = 15.0;  // scene points within the model's box grown by this are used
  int render_stride_px = 3;      // model surface samples: every n-th rendered pixel per view
  int max_views = 8;             // views the visible model surface is gathered from
  double visibility_delta_mm = 15.0;  // model points farther behind the measured depth are hidden
};

struct InstanceFit {
  Rigid3d world_from_model;
  double rmse_mm = -1.0;
  double inlier_fraction = 0.0;  // model surface points with a scene point within icp.inlier_distance_mm
  int model_points = 0;
  int scene_points = 0;
  std::string failure;

  bool ok() const { return failure.empty(); }
};

// ICP (PCL, point-to-point) of the model's surface, as visible in the given frames (rendered,
// and not hidden behind their measured depth: back faces and the side resting on the table
// never attract scene points), against the points of `scene_cloud` (world frame; one frame's
// cloud or the fused cloud of all) near the instance. One frame: pass that frame alone in both.
InstanceFit refineInstanceWithIcp(const ObjectModel& model, const Rigid3d& world_from_model,
                                  const std::vector<Eigen::Vector3f>& scene_cloud,
                                  const std::vector<RegisteredDepth>& views, const InstanceIcpOptions& options = {});
// The same, point-to-plane against a cloud with normals (fuseRegisteredOrientedClouds): the
// better choice for nearly symmetric objects (see alignPoints).
InstanceFit refineInstanceWithIcp(const ObjectModel& model, const Rigid3d& world_from_model,
                                  const OrientedCloud& scene_cloud, const std::vector<RegisteredDepth>& views,
                                  const InstanceIcpOptions& options = {});

// Fit feedback: rendered minus measured depth (mm) where both exist, NaN elsewhere (CV_32F).
// Positive = the model lies behind the measured surface.
cv::Mat depthDifferenceMap(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& measured_depth_mm,
                           const Intrinsics& intrinsics);

}  // namespace lchf::annotation
