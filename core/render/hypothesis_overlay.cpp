#include "render/hypothesis_overlay.h"

#include <opencv2/imgproc.hpp>

#include "render/rasterizer.h"

namespace lchf {
namespace {

const cv::Scalar kRejectedGrey(150, 150, 150);
const cv::Scalar kHighlight(255, 255, 255);

void drawAxes(cv::Mat& out, const Intrinsics& k, const HypothesisDrawing& h) {
  const double length = 0.5 * h.model->diameter();
  const Eigen::Vector3d origin = h.cam_from_model * Eigen::Vector3d::Zero();
  if (origin.z() <= 1.0) return;
  const Eigen::Vector2d o = k.project(origin);
  const cv::Scalar colours[3] = {{0, 0, 255}, {0, 200, 0}, {255, 80, 0}};  // BGR: x red, y green, z blue
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d tip = h.cam_from_model * (length * Eigen::Vector3d::Unit(axis));
    if (tip.z() <= 1.0) continue;
    const Eigen::Vector2d t = k.project(tip);
    cv::line(out, {cvRound(o.x()), cvRound(o.y())}, {cvRound(t.x()), cvRound(t.y())}, colours[axis],
             h.highlighted ? 3 : 2, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat drawHypotheses(const cv::Mat& bgr, const Intrinsics& intrinsics, const std::vector<HypothesisDrawing>& hypotheses,
                       const HypothesisStyle& style) {
  CV_Assert(bgr.type() == CV_8UC3);
  Intrinsics k = intrinsics;
  k.width = bgr.cols;
  k.height = bgr.rows;
  cv::Mat out = bgr.clone();
  // Rejected first, valid over them, the highlighted one last so it is never covered.
  std::vector<size_t> order;
  for (int pass = 0; pass < 3; ++pass) {
    for (size_t i = 0; i < hypotheses.size(); ++i) {
      const auto& h = hypotheses[i];
      const int rank = h.highlighted ? 2 : h.valid ? 1 : 0;
      if (rank == pass && h.model != nullptr && (h.valid || h.highlighted || style.rejected)) order.push_back(i);
    }
  }
  for (size_t i : order) {
    const HypothesisDrawing& h = hypotheses[i];
    const cv::Mat mask = renderMask(k, {h.model, h.cam_from_model});
    if (cv::countNonZero(mask) == 0) continue;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    const cv::Scalar colour(h.colour_bgr[0], h.colour_bgr[1], h.colour_bgr[2]);
    if (h.valid || h.highlighted) {
      cv::Mat filled = out.clone();
      filled.setTo(colour, mask);
      cv::addWeighted(filled, style.fill_alpha, out, 1.0 - style.fill_alpha, 0.0, out);
      cv::drawContours(out, contours, -1, colour, 2, cv::LINE_AA);
      if (h.highlighted) cv::drawContours(out, contours, -1, kHighlight, 3, cv::LINE_AA);
      if (style.axes) drawAxes(out, k, h);
    } else {
      cv::drawContours(out, contours, -1, kRejectedGrey, 1, cv::LINE_AA);
    }
    if (style.labels && !h.label.empty()) {
      const cv::Rect box = cv::boundingRect(mask);
      const cv::Point at(box.x, std::max(12, box.y - 4));
      const cv::Scalar text = h.highlighted ? kHighlight : (h.valid ? colour : kRejectedGrey);
      cv::putText(out, h.label, at + cv::Point(1, 1), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 2, cv::LINE_AA);
      cv::putText(out, h.label, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, text, 1, cv::LINE_AA);
    }
  }
  return out;
}

void markPoints(cv::Mat& bgr, const std::vector<cv::Point2d>& points, int highlighted, int radius) {
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Point p(cvRound(points[i].x), cvRound(points[i].y));
    const bool hi = static_cast<int>(i) == highlighted;
    cv::circle(bgr, p, radius, hi ? kHighlight : cv::Scalar(255, 255, 0), hi ? 3 : 1, cv::LINE_AA);
    cv::drawMarker(bgr, p, hi ? kHighlight : cv::Scalar(255, 255, 0), cv::MARKER_CROSS, 5, 1);
  }
}

}  // namespace lchf
