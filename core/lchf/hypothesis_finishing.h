#pragma once
// The final round's last steps on the detector's hypotheses (internal to lchf/detector.cpp).
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "lchf/detector.h"
#include "lchf/forest.h"
#include "model/object_model.h"

namespace lchf::detector::detail {

// The final segmentation M = B(theta) n Z (Sec. 3.2): each hypothesis' `segmentation` is the
// projected 3D bounding box of the model at its pose, intersected with the pixels whose
// foreground probability (`foreground`, CV_32F) exceeds 0.5.
void segmentHypotheses(const Forest& forest, const Intrinsics& k, const cv::Mat& foreground,
                       std::vector<Hypothesis>* hypotheses);

// ICP (PCL, lchf/icp_refine.h) of the valid hypotheses on the scene points of their
// segmentation; a hypothesis whose ICP does not converge keeps its pose. Only the valid ones:
// ICP is the slow part, and only they are reported.
void refineValidWithIcp(const ObjectModel& model, const Forest& forest, const cv::Mat& depth_mm, const Intrinsics& k,
                        std::vector<Hypothesis>* hypotheses);

}  // namespace lchf::detector::detail
