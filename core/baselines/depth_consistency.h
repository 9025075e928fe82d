#pragma once
// The depth-consistency check of the LINEMOD paper's post-processing (Hinterstoisser et al.,
// ACCV 2012), used by both baselines to verify and score their poses the same way: the model is
// rendered at the pose; of its pixels with a measured depth, those within `tolerance_mm` of the
// rendered depth agree, those measured farther than the model disagree (the model would float
// in front of the scene), and those measured nearer are occluded and count half against it:
// a pose sunk into the table would otherwise be "consistent" through its few visible pixels.
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::baselines {

struct DepthConsistency {
  double score = 0.0;       // agreeing / (agreeing + disagreeing + occluded / 2); 0 when nothing counts
  int agreeing = 0, disagreeing = 0, occluded = 0;
};

DepthConsistency depthConsistency(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                                  const Intrinsics& intrinsics, double tolerance_mm = 15.0);

}  // namespace lchf::baselines
