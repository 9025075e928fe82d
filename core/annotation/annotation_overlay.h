#pragma once
// The annotation view of one frame: every placed instance projected onto the colour image,
// with the parts hidden behind the measured depth drawn differently from the visible ones
// (hatched instead of filled), proposals as dashed outlines, and the keypoints clicked in the frame, numbered, with a line to
// where the registration puts them. Drawn by the core so the studio, its screenshots and the
// tests see the same picture.
#include <Eigen/Core>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::annotation {

struct OverlayInstance {
  const ObjectModel* model = nullptr;
  Rigid3d cam_from_model;
  cv::Vec3b colour_bgr{0, 200, 255};
  bool selected = false;
  std::string label;  // drawn at the projected centre, e.g. "#3 obj 2"
  // A proposal waiting to be accepted (proposals/): a dashed outline only, no fill and no
  // hatching, so it is never mistaken for an instance.
  bool proposal = false;
};

struct OverlayKeypoint {
  int keypoint_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool active = false;   // the keypoint the next click sets
  bool outlier = false;  // the registration did not use it
  std::optional<Eigen::Vector2d> predicted;  // where the registered world keypoint projects
};

struct AnnotationOverlayOptions {
  double fill_alpha = 0.4;
  // A rendered model pixel is hidden when the measured surface is nearer than it by more
  // than this (BOP's visibility tolerance).
  double hidden_delta_mm = 15.0;
  int hatch_period_px = 6;  // hidden parts: one diagonal line every this many pixels
};

// Masks of one drawing, for tests and fit feedback: per instance (in input order) the pixels
// drawn as visible and as hidden.
struct OverlayMasks {
  std::vector<cv::Mat> visible;  // CV_8U, 255 = visible part
  std::vector<cv::Mat> hidden;   // CV_8U, 255 = part behind the measured depth
};

// `depth_mm` may be empty (everything counts as visible). Instances occlude each other.
cv::Mat drawAnnotationOverlay(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                              const std::vector<OverlayInstance>& instances,
                              const std::vector<OverlayKeypoint>& keypoints,
                              const AnnotationOverlayOptions& options = {}, OverlayMasks* masks = nullptr);

// A diverging false colour for a depth-difference map (depthDifferenceMap): blue where the
// model lies in front of the measured surface, red behind, white at zero, saturating at
// +-range_mm; black where the map is NaN.
cv::Mat colouriseDepthDifference(const cv::Mat& difference_mm, double range_mm);
// The matching colour bar, `height` pixels from +range (top) to -range (bottom).
cv::Mat depthDifferenceColourBar(int height, int width = 16);

}  // namespace lchf::annotation
