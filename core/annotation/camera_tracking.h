#pragma once
// Automatic camera registration of a handheld RGB-D sequence, no keypoint clicked:
//  1. RGB-D odometry between neighbouring frames (OpenCV contrib's cv::rgbd::RgbdICPOdometry:
//     photometric and point-to-plane terms over an image pyramid), from the reference frame
//     outwards in both directions; each frame is aligned to the nearest frame already tracked,
//     so a frame that fails does not break the chain;
//  2. each alignment is judged on the depth: the share of the frame's depth points that land
//     within the tolerance of the other frame's measured surface, and their RMS distance. A frame
//     without depth, or one whose alignment explains too little, is reported as failed and gets
//     no pose (better no camera than a wrong one);
//  3. loop constraints: each frame aligned again to the next few frames and to frames further
//     on seen from near the same place, all the measured motions solved together in a pose
//     graph (annotation/pose_graph.h), which outvotes a bad step instead of chaining it; then
//     every frame refined against all the others on the depth (annotation/registration_icp.h).
// Keypoints the user clicked join in two ways. A frame that failed is repaired: one keypoint
// seen in the failed frame and in a tracked one pins the translation, and the odometry starts
// from the camera turned about it in steps (with three or more keypoints, a rigid fit gives the
// whole pose); a result that moves the keypoints is refused. And every keypoint seen in two or
// more tracked frames is a point pair in the pose graph, solved jointly with the odometry.
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "annotation/registration_icp.h"
#include "annotation/rgbd_alignment.h"
#include "annotation/sequence_registration.h"
#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "util/progress.h"

namespace lchf::annotation {

struct TrackingFrame {
  int im_id = 0;
  cv::Mat colour;    // CV_8UC3 BGR (or CV_8U grey)
  cv::Mat depth_mm;  // CV_32F millimetres, 0 = no measurement
  Intrinsics intrinsics;
};

struct TrackingOptions {
  AlignmentOptions alignment;
  double min_agreement = 0.3;     // step 2: an alignment whose depth agrees less has failed
  double min_depth_share = 0.05;  // of a frame's pixels with a depth: fewer is "no depth"
  // Repairs: an alignment from the keypoints is kept only if it leaves every keypoint within
  // this of where the tracked frames saw it.
  double keypoint_tolerance_mm = 15.0;
  // Step 3: each frame aligned again to the next `neighbour_span` tracked frames, and to at most
  // `max_loops_per_frame` frames further on whose cameras the chain puts within these limits;
  // edges whose depth agrees less than `min_loop_agreement`, or that move further than the
  // correction limits from the chain, are left out.
  int neighbour_span = 4;
  int max_loops_per_frame = 2;
  double loop_max_deg = 20.0, loop_max_mm = 250.0;
  double min_loop_agreement = 0.6;
  double loop_max_correction_mm = 20.0, loop_max_correction_deg = 2.0;  // from the chained poses
  // After the solve, loop edges whose error exceeds this (in the graph's sigmas: 1 mm, 0.1 deg)
  // are dropped and the graph solved again.
  double loop_rejection = 3.0;
  bool pose_graph = true;
  // Keypoints seen in two or more tracked frames join the pose graph as point pairs with this
  // error (a click's lifted point: about 2 mm rms along the ray, docs/annotation.md).
  double keypoint_sigma_mm = 2.0;
  // Then the depth-only refinement of every frame against all the others (annotation/
  // registration_icp.h). On the generated sequences of the tests it lowered the worst camera
  // error from 1.39 to 1.14 mm (it raised seed 7's from 0.51 to 0.73 and lowered seed 8's from
  // 1.20 to 0.69), and it needs no texture.
  bool refine = true;
  RegistrationIcpOptions refinement;
};

struct TrackedCamera {
  bool tracked = false;
  int aligned_to = -1;        // the im_id it was aligned to (-1: the reference, or failed)
  bool from_keypoints = false;  // repaired: the odometry started from the clicked keypoints
  double agreement = 0.0;     // of step 2
  double residual_mm = -1.0;  // RMS depth distance of the agreeing points (after step 3 when refined)
  std::string failure;        // why it has no pose; empty when tracked
};

struct TrackingResult {
  std::map<int, Rigid3d> world_from_cam;  // tracked frames; the reference is the world
  std::map<int, TrackedCamera> frames;    // every frame
  int failed() const;
};

// `frames` in recording order; `reference_im_id` one of them. `keypoints` (optional): the
// user's sightings (repairs and point pairs, above). Throws
// std::invalid_argument for an unknown reference, Cancelled when `progress` asks.
TrackingResult trackCameras(const std::vector<TrackingFrame>& frames, int reference_im_id,
                            const std::vector<KeypointSighting>& keypoints = {}, const TrackingOptions& options = {},
                            ProgressSink* progress = nullptr);

}  // namespace lchf::annotation
