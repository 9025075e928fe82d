#pragma once
// ICP refinement of a hypothesis on the scene points of its occlusion-aware mask only
// (Sec. 3.2, "Final segmentation": ICP fails when the occluder's points are included).
// The model side is the model's surface visible from the camera at the hypothesis (rendered),
// so back faces never attract scene points.
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::detector {

struct IcpOptions {
  int max_iterations = 30;
  double max_correspondence_mm = 15.0;  // first pass; a second pass uses a third of it
  int stride_px = 2;                    // subsampling of both point sets
};

struct IcpResult {
  Rigid3d cam_from_model;
  double rmse_mm = -1.0;     // of the inlier correspondences; -1 when ICP could not run
  double inlier_fraction = 0.0;
  bool converged = false;
};

// `mask` (CV_8U, may be empty for "all pixels") limits the scene points; only points within the
// model's diameter of the hypothesis centre are used either way.
IcpResult refineWithIcp(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                        const Intrinsics& intrinsics, const cv::Mat& mask, const IcpOptions& options = {});

}  // namespace lchf::detector
