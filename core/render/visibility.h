#pragma once
// BOP ground-truth statistics of a frame (scene_gt_info.json) and its masks, computed the way
// the BOP toolkit does (calc_gt_info.py, visibility.py in 'bop19' mode):
//   mask      the object rendered alone (amodal, full silhouette);
//   valid     mask pixels where the measured depth is > 0;
//   visib     mask pixels where the object's rendered surface is at most `delta` (15 mm) behind
//             the measured one along the pixel's ray (distances, as the toolkit, not depths),
//             plus mask pixels with no measured depth (bop19: not occluded as far as anyone
//             can tell);
//   visib_fract = px_count_visib / px_count_all; bboxes [x, y, w, h] with w and h the last
//   minus the first pixel (the toolkit's calc_2d_bbox), both -1s when nothing is visible.
// Like the toolkit, the object is rendered on a canvas three times the image size (the image in
// its middle), so px_count_all and bbox_obj include the parts outside the image; the mask
// images and all other counts are of the image itself.
#include <vector>

#include <opencv2/core.hpp>

#include "dataset/bop_types.h"
#include "render/gt_overlay.h"

namespace lchf {

struct InstanceVisibility {
  GtInfo info;
  cv::Mat mask;        // CV_8U 0/255
  cv::Mat mask_visib;  // CV_8U 0/255
};

constexpr double kBopVisibilityDeltaMm = 15.0;

std::vector<InstanceVisibility> computeVisibility(const Intrinsics& intrinsics, const cv::Mat& measured_depth_mm,
                                                  const std::vector<PosedModel>& instances,
                                                  double delta_mm = kBopVisibilityDeltaMm);

// [x, y, last x - x, last y - y] of the non-zero pixels (the toolkit's convention); -1s when none.
BBox boundingBoxOf(const cv::Mat& mask);

}  // namespace lchf
