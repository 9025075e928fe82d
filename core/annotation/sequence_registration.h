#pragma once
// Joint registration of a handheld RGB-D sequence from keypoints clicked in many frames.
//
// Chaining pairwise fits (frame 1 to 0, 2 to 1, ...) lets every error carry into all later
// frames. Instead all frames are solved together, with the reference frame's camera as the
// world (world_from_cam = identity there):
//   1. pairwise RANSAC rigid fits between frames sharing >= 3 keypoints, grown into a spanning
//      tree from the reference (strongest pairs first) to initialise every pose;
//   2. generalised Procrustes alternation over all frames and all correspondences: each world
//      keypoint = mean of its transformed observations, each pose = least-squares fit of its
//      observations to the world keypoints; observations far from their keypoint are outliers;
//   3. a bundle adjustment that minimises the pixel reprojection error plus the depth error of
//      every observation, each weighted by its own noise. A click a pixel off lands on another
//      point of the surface, so on a slanted surface the lifted depth is off by the depth
//      gradient times the click error (on a slanted table more than the sensor noise:
//      docs/annotation.md); step 2 takes that as 3D noise. Step 3 compares the predicted
//      depth with the measured depth moved along the gradient to where the keypoint projects,
//      which leaves only the sensor's noise in the depth term, and the click's in the pixel term.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "annotation/rigid_fit.h"
#include "geometry/camera.h"
#include "geometry/rigid3d.h"

namespace lchf::annotation {

// One keypoint seen in one frame: the click and the point lifted from the frame's depth.
struct KeypointSighting {
  int keypoint_id = 0;
  int im_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Eigen::Vector3d point_in_cam = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector2d depth_gradient = Eigen::Vector2d::Zero();  // dz/du, dz/dv at the click (LiftResult)
  double plane_rmse_mm = 0.0;  // of the lift: large where the click is on a corner or a curved patch
};

struct RegistrationOptions {
  RigidFitOptions pairwise{15.0, 1000, 1, 2.0, true};  // threshold 15 mm for frame-pair RANSAC
  int procrustes_iterations = 200;
  double outlier_threshold_mm = 15.0;  // sightings farther than this from their keypoint are dropped
  bool bundle_adjust = true;
  double pixel_sigma_px = 1.0;  // noise of a click
  // Noise of a lifted depth once the gradient is accounted for: sqrt(depth_sigma_mm^2 +
  // (plane_rmse_weight * plane_rmse_mm)^2). A plane fitted to a 7x7 window on a flat patch is
  // good to a fraction of a millimetre; on a corner or a curved patch the plane is the wrong
  // model and its residual says so, far larger (docs/annotation.md has the figures).
  double depth_sigma_mm = 0.3;
  double plane_rmse_weight = 1.0;
  int bundle_iterations = 50;
  // Badly constrained frames are flagged, not dropped: fewer shared keypoints than this, ...
  int min_shared_keypoints = 3;
  // ... shared keypoints whose spread across their main line is below this (mm rms; the
  // rotation about that line is then weakly determined), ...
  double min_spread_mm = 20.0;
  // ... or a residual above these.
  double max_frame_rmse_mm = 5.0;
  double max_frame_rmse_px = 3.0;
};

struct FrameReport {
  int im_id = 0;
  bool registered = false;
  int keypoints = 0;  // sightings in this frame
  int shared = 0;     // of which keypoints also seen (as inliers) in another registered frame
  int inliers = 0;    // sightings used in the joint solution
  double rmse_mm = 0.0;  // 3D distance of its sightings to their world keypoints
  double rmse_px = 0.0;  // reprojection error of the world keypoints in this frame
  std::vector<std::string> warnings;  // why this frame is badly constrained; empty when fine

  bool badlyConstrained() const { return !warnings.empty(); }
};

struct KeypointReport {
  int keypoint_id = 0;
  int frames = 0;   // sightings
  int inliers = 0;  // sightings used
  double rmse_mm = 0.0;
  double rmse_px = 0.0;
  std::optional<Eigen::Vector3d> point_in_world;  // when seen in a registered frame
};

struct SightingResidual {
  int keypoint_id = 0;
  int im_id = 0;
  double residual_mm = 0.0;
  double residual_px = 0.0;
  bool inlier = false;
};

struct RegistrationResult {
  std::map<int, Rigid3d> world_from_cam;  // registered frames only
  std::map<int, FrameReport> frames;      // every frame of the input
  std::map<int, KeypointReport> keypoints;
  std::vector<SightingResidual> sightings;
  std::string failure;  // empty on success (even when some frames could not be registered)

  bool ok() const { return failure.empty(); }
};

// `intrinsics` per im_id: every frame to report on (frames without sightings are reported as
// not registered). `reference_im_id` becomes the world frame. Never throws for bad input.
RegistrationResult registerSequence(const std::vector<KeypointSighting>& sightings,
                                    const std::map<int, Intrinsics>& intrinsics, int reference_im_id,
                                    const RegistrationOptions& options = {});

}  // namespace lchf::annotation
