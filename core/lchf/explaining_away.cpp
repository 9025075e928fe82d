#include "lchf/explaining_away.h"

#include "lchf/verification.h"

namespace lchf::detector {

ExplainedPixels::ExplainedPixels(const ObjectModel& mesh, const cv::Mat& depth_mm, const Intrinsics& k,
                                 double tolerance_mm)
    : mesh_(mesh), depth_mm_(depth_mm), k_(k), tolerance_mm_(tolerance_mm),
      mask_(cv::Mat::zeros(depth_mm.size(), CV_8U)) {}

void ExplainedPixels::add(const Rigid3d& cam_from_model) {
  markExplainedPixels(mesh_, cam_from_model, depth_mm_, k_, tolerance_mm_, &buffer_, &mask_);
}

bool ExplainedPixels::addIfMostlyNew(const Rigid3d& cam_from_model, double max_overlap) {
  cv::Mat trial = mask_.clone();
  long already = 0;
  const long count = markExplainedPixels(mesh_, cam_from_model, depth_mm_, k_, tolerance_mm_, &buffer_, &trial, &already);
  if (count == 0 || already > max_overlap * count) return false;
  mask_ = trial;
  return true;
}

}  // namespace lchf::detector
