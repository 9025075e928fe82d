#pragma once
// Visible Surface Discrepancy (Hodan et al. 2016; BOP's VSD with its 2019 visibility rule): how
// much of the object's visible surface the estimate gets wrong, in [0, 1]. Unlike ADD/ADI it
// only judges what the camera can see, so poses that look the same (a symmetric object, a cup
// with its handle hidden) are equally right. Depth images (mm along the optical axis) stand in
// for BOP's distance images.
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::eval {

struct VsdOptions {
  double delta_mm = 15.0;  // visibility tolerance: a model pixel up to this far behind the measurement is visible
  double tau_mm = 20.0;    // misalignment tolerance: visible pixels whose depths differ by this or more are wrong
  double threshold = 0.3;  // a pose is correct when its VSD is below this (BOP: theta)
};

// The measure on given depth images (CV_32F, 0 = none): `estimate` and `truth` are the object
// alone rendered at the two poses, `measured` the frame's depth (0 where the sensor saw nothing).
// Visible: rendered, and not more than delta behind the measurement (or nothing measured there);
// the estimate is also visible where it is rendered and the truth is visible. Then
// e = (pixels of the union visible in only one + pixels of the intersection with
//      |estimate - truth| >= tau) / pixels of the union; 1 when the union is empty.
double vsdFromDepths(const cv::Mat& estimate, const cv::Mat& truth, const cv::Mat& measured, const VsdOptions& options = {});

// Renders the model at both poses with the frame's intrinsics and measures them.
double vsdError(const ObjectModel& model, const Rigid3d& estimate, const Rigid3d& truth, const cv::Mat& measured_depth_mm,
                const Intrinsics& intrinsics, const VsdOptions& options = {});

}  // namespace lchf::eval
