#pragma once
// Detected poses drawn on a colour image: each hypothesis's projected mesh (filled and
// outlined when valid, a thin grey outline when rejected), its 3D axes and a score label; one
// hypothesis can be highlighted. Shared by the studio's inspector and the presentation export.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf {

struct HypothesisDrawing {
  const ObjectModel* model = nullptr;
  Rigid3d cam_from_model;
  cv::Vec3b colour_bgr{0, 200, 255};
  bool valid = true;
  bool highlighted = false;
  std::string label;  // e.g. "obj 1  0.62"; empty: none
};

struct HypothesisStyle {
  double fill_alpha = 0.35;   // valid hypotheses' silhouettes
  bool axes = true;           // x red, y green, z blue, half the diameter long
  bool labels = true;
  bool rejected = true;       // draw rejected hypotheses at all
};

cv::Mat drawHypotheses(const cv::Mat& bgr, const Intrinsics& intrinsics, const std::vector<HypothesisDrawing>& hypotheses,
                       const HypothesisStyle& style = {});

// Marks image points (e.g. vote peaks) with rings of `radius` px; `highlighted` gets a thicker
// white ring. Draws in place on a CV_8UC3 image.
void markPoints(cv::Mat& bgr, const std::vector<cv::Point2d>& points, int highlighted = -1, int radius = 9);

}  // namespace lchf
