#pragma once
// Explaining away (beyond the paper; DetectorOptions::explain_away): the pixels the hypotheses
// kept so far explain (rendered, with a measured depth within the verification's tolerance),
// and the rule a later pass's hypothesis must pass to be kept: most of the pixels it explains
// were not explained yet. Side by side in a pile, two instances' vote peaks lie closer than the
// suppression disc and the stronger hides the other; the detector silences the patches on
// explained pixels and looks at the peaks of the remaining votes (lchf/detector.cpp).
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"
#include "render/rasterizer.h"

namespace lchf::detector {

class ExplainedPixels {
 public:
  ExplainedPixels(const ObjectModel& mesh, const cv::Mat& depth_mm, const Intrinsics& k, double tolerance_mm);

  // Marks what a kept hypothesis explains.
  void add(const Rigid3d& cam_from_model);
  // Marks what the hypothesis explains and returns true when it explains something and at most
  // `max_overlap` of it was explained already; otherwise leaves the mask as it was.
  bool addIfMostlyNew(const Rigid3d& cam_from_model, double max_overlap);

  const cv::Mat& mask() const { return mask_; }  // CV_8U, 255 where explained

 private:
  const ObjectModel& mesh_;
  const cv::Mat& depth_mm_;
  const Intrinsics& k_;
  double tolerance_mm_;
  cv::Mat mask_;
  RenderResult buffer_;
};

}  // namespace lchf::detector
