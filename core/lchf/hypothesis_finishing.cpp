#include "lchf/hypothesis_finishing.h"

#include <opencv2/imgproc.hpp>

#include "lchf/icp_refine.h"

namespace lchf::detector::detail {

void segmentHypotheses(const Forest& forest, const Intrinsics& k, const cv::Mat& foreground,
                       std::vector<Hypothesis>* hypotheses) {
  const cv::Mat z = foreground > 0.5f;
  for (Hypothesis& h : *hypotheses) {
    std::vector<cv::Point2f> corners;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3f corner = forest.bbox_min + Eigen::Vector3f((c & 1) ? forest.bbox_size.x() : 0.0f,
                                                                       (c & 2) ? forest.bbox_size.y() : 0.0f,
                                                                       (c & 4) ? forest.bbox_size.z() : 0.0f);
      const Eigen::Vector3d p = h.cam_from_model * corner.cast<double>();
      if (p.z() <= 0.0) continue;
      const Eigen::Vector2d uv = k.project(p);
      corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    h.segmentation = cv::Mat::zeros(foreground.size(), CV_8U);
    if (corners.size() < 3) continue;
    std::vector<cv::Point2f> hull;
    cv::convexHull(corners, hull);
    std::vector<cv::Point> polygon(hull.begin(), hull.end());
    cv::fillConvexPoly(h.segmentation, polygon, cv::Scalar(255));
    h.segmentation &= z;
  }
}

void refineValidWithIcp(const ObjectModel& model, const Forest& forest, const cv::Mat& depth_mm, const Intrinsics& k,
                        std::vector<Hypothesis>* hypotheses) {
  for (Hypothesis& h : *hypotheses) {
    if (!h.valid) continue;
    IcpOptions icp;
    icp.stride_px = 3;
    const IcpResult r = refineWithIcp(model, h.cam_from_model, depth_mm, k, h.segmentation, icp);
    if (!r.converged) continue;
    h.cam_from_model = r.cam_from_model;
    h.centre_in_cam = r.cam_from_model * forest.centre_in_model.cast<double>();
    h.icp_rmse_mm = r.rmse_mm;
  }
}

}  // namespace lchf::detector::detail
