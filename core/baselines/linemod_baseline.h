#pragma once
// Holistic LINEMOD (Hinterstoisser et al.) through OpenCV contrib's cv::linemod, the baseline
// the paper compares against: colour gradients and depth normals, one template per training
// view rendered by our renderer from the same icosahedron viewpoints as the forest (at several
// distances, since LINEMOD templates are not scale invariant). A match gives the view's
// rotation and, from the match position and the measured depth, the translation; the
// depth-consistency check of the LINEMOD paper then verifies it, optionally followed by ICP.
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <vector>

#include "baselines/baseline_types.h"
#include "geometry/camera.h"
#include "model/object_model.h"
#include "render/viewpoints.h"
#include "util/progress.h"

namespace cv::linemod {
class Detector;
struct Match;
}

namespace lchf::baselines {

struct LinemodOptions {
  ViewpointOptions viewpoints;   // directions as the forest's; radii below
  std::vector<double> radii_mm = {600.0, 800.0, 1000.0};
  Intrinsics camera{575.0, 575.0, 319.5, 239.5, 640, 480};
  float match_threshold = 80.0f;  // cv::linemod similarity, percent
  std::string validate() const;
};

class LinemodBaseline {
 public:
  // Renders and adds the templates; throws std::invalid_argument for bad options, Cancelled.
  LinemodBaseline(std::shared_ptr<const ObjectModel> model, int obj_id, const LinemodOptions& options = {},
                  ProgressSink* progress = nullptr);
  ~LinemodBaseline();
  LinemodBaseline(const LinemodBaseline&) = delete;
  LinemodBaseline& operator=(const LinemodBaseline&) = delete;

  // `bgr` CV_8UC3 and `depth_mm` CV_32F of one size (DataError-free: std::invalid_argument).
  std::vector<BaselineDetection> detect(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                                        const BaselineOptions& options = {}) const;
  // cv::linemod's own match alone (no depth check, no ICP, no suppression): the plain baseline
  // the speed benchmark compares the detector with. Sorted by similarity.
  std::vector<cv::linemod::Match> match(const cv::Mat& bgr, const cv::Mat& depth_mm) const;
  int templateCount() const { return static_cast<int>(views_.size()); }

 private:
  struct View {
    Rigid3d cam_from_model;   // at training: the model on the optical axis
    cv::Point2d centre_offset;  // model origin's pixel minus the template box's top-left
    cv::Mat depth_crop;       // rendered depth inside the template box (mm)
  };
  std::shared_ptr<const ObjectModel> model_;
  int obj_id_;
  LinemodOptions options_;
  std::shared_ptr<cv::linemod::Detector> detector_;
  std::vector<View> views_;  // by template id
};

}  // namespace lchf::baselines
