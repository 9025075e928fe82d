#pragma once
// The 3D position of a clicked keypoint from the measured depth around the click.
//
// A click rarely lands on a pixel with a clean depth: real depth has holes (specularities,
// shadowing next to edges) and a keypoint on an object corner has the background right beside
// it. So the depth is not read at one pixel: the valid depths of a small window are split into
// surfaces at depth jumps, the surface whose samples are nearest to the click is chosen, and
// a plane is fitted to it in inverse depth (1/z is exactly linear in (u, v) for a plane, so a
// slanted table is handled without bias) and evaluated at the sub-pixel click. The point is
// then back-projected with the frame's intrinsics at that sub-pixel position.
#include <Eigen/Core>
#include <optional>
#include <opencv2/core.hpp>
#include <string>

#include "geometry/camera.h"

namespace lchf::annotation {

struct LiftOptions {
  int window_radius_px = 3;      // first window: (2r+1)^2 pixels about the click
  int max_window_radius_px = 7;  // grown up to this when the first window has too few depths
  int min_samples = 6;           // valid depths the chosen surface needs
  // Two depths belong to different surfaces when they differ by more than this plus 2% of the
  // depth (noise and quantisation of structured light grow with distance).
  double surface_gap_mm = 8.0;
  double max_plane_residual_mm = 6.0;  // samples farther than this from the fitted plane are dropped
  // Nearest sample of the chosen surface farther than this from the click: the click is on a
  // hole or on a surface the window only touches, and no depth is reported.
  double max_sample_distance_px = 3.5;
};

struct LiftResult {
  std::optional<Eigen::Vector3d> point_in_cam;  // camera frame, mm; empty on failure
  double depth_mm = 0.0;                        // z of point_in_cam
  // How the surface's depth changes across the image at the click (dz/du, dz/dv, mm per
  // pixel). A click that is off by a pixel lands on another point of the surface: the depth
  // error this causes is along the gradient, which registration uses to model it.
  Eigen::Vector2d depth_gradient = Eigen::Vector2d::Zero();
  double plane_rmse_mm = 0.0;                   // residual of the surface fit
  int samples = 0;                              // depths used
  std::string failure;                          // why there is no point; empty on success

  bool ok() const { return point_in_cam.has_value(); }
};

// `depth_mm` is CV_32F millimetres with 0 (or NaN) for no measurement; `pixel` is the click in
// the OpenCV convention (integer coordinates at pixel centres). Never throws for bad clicks:
// outside the image, no depth near, or an empty depth image give a failure message.
LiftResult liftKeypoint(const cv::Mat& depth_mm, const Intrinsics& intrinsics, const Eigen::Vector2d& pixel,
                        const LiftOptions& options = {});

}  // namespace lchf::annotation
