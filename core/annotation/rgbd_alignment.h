#pragma once
// Aligning two RGB-D frames of one camera, for camera tracking (annotation/camera_tracking.h):
// OpenCV contrib's RGB-D odometry (cv::rgbd::RgbdICPOdometry: photometric and point-to-plane
// terms over an image pyramid) from one or more starting guesses, a starting guess of its own
// from ORB features lifted on the depth (for motions too large for the odometry alone), and a
// judgement of the result on the depth. Every frame's pyramids and normals are computed once,
// so a frame aligned to several others costs its preparation once; align() is thread-safe.
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"

namespace lchf::annotation {

struct AlignmentOptions {
  double min_depth_mm = 100.0, max_depth_mm = 4000.0;
  double max_depth_difference_mm = 70.0;  // odometry correspondences farther apart are dropped
  double max_step_mm = 300.0, max_step_deg = 30.0;  // larger motions are rejected
  double points_part = 0.3;  // of the pixels the odometry uses (its default 0.07 left steps 3 mm off)
  double agreement_mm = 10.0;
  int features = 1500;  // ORB features per frame
};

struct AlignedFrame {
  cv::Mat colour;  // CV_8UC3 or CV_8U
  cv::Mat depth_mm;
  Intrinsics intrinsics;
};

struct Judgement {
  double agreement = 0.0;  // share of the source's depth points landing on a measured pixel of the other frame within the tolerance
  double rmse_mm = -1.0;   // of those
};

struct Alignment {
  bool ok = false;
  Rigid3d dst_from_src;
  Judgement judgement;
};

class RgbdAligner {
 public:
  // All frames must share the intrinsics of the first (std::invalid_argument otherwise).
  RgbdAligner(std::vector<AlignedFrame> frames, const AlignmentOptions& options);

  // Of the frame's pixels, the share with a usable depth.
  double depthShare(size_t i) const { return prepared_[i].depth_share; }
  // dst_from_src from ORB matches (mutual nearest), RANSAC on their lifted points.
  std::optional<Rigid3d> featureGuess(size_t src, size_t dst) const;
  // The odometry from each guess (dst_from_src); the best judged result.
  Alignment align(size_t src, size_t dst, const std::vector<Rigid3d>& guesses) const;
  Judgement judge(size_t src, size_t dst, const Rigid3d& dst_from_src) const;

 private:
  struct Prepared {
    cv::Ptr<cv::rgbd::OdometryFrame> frame;  // with its cache (pyramids, normals)
    double depth_share = 0.0;
    std::vector<Eigen::Vector3d> feature_points;  // ORB features with a depth, camera frame (mm)
    cv::Mat descriptors;
  };
  cv::Ptr<cv::rgbd::RgbdICPOdometry> makeOdometry() const;

  std::vector<AlignedFrame> frames_;
  AlignmentOptions options_;
  cv::Mat camera_;
  std::vector<Prepared> prepared_;
};

}  // namespace lchf::annotation
