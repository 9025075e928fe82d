#include "annotation/annotation_overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/rasterizer.h"

namespace lchf::annotation {
namespace {

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kKeypoint(0, 230, 255);   // yellow (BGR)
const cv::Scalar kActive(255, 255, 0);     // cyan
const cv::Scalar kOutlier(60, 60, 255);    // red
const cv::Scalar kPrediction(255, 120, 255);

void drawOutline(cv::Mat& out, const cv::Mat& mask, const cv::Scalar& colour, int thickness) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, colour, thickness, cv::LINE_AA);
}

// Every other run of `dash` contour pixels: the outline of a proposal. Not antialiased: the
// smoothing would close the gaps between dashes this short.
void drawDashedOutline(cv::Mat& out, const cv::Mat& mask, const cv::Scalar& colour, int thickness, int dash = 8) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& contour : contours) {
    for (size_t i = 0; i + 1 < contour.size(); ++i) {
      if ((i / dash) % 2 == 0) cv::line(out, contour[i], contour[i + 1], colour, thickness, cv::LINE_8);
    }
  }
}

void drawLabel(cv::Mat& out, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat drawAnnotationOverlay(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                              const std::vector<OverlayInstance>& instances,
                              const std::vector<OverlayKeypoint>& keypoints, const AnnotationOverlayOptions& options,
                              OverlayMasks* masks) {
  CV_Assert(bgr.type() == CV_8UC3);
  Intrinsics k = intrinsics;
  k.width = bgr.cols;
  k.height = bgr.rows;
  cv::Mat out = bgr.clone();
  const bool have_depth = !depth_mm.empty() && depth_mm.type() == CV_32F && depth_mm.size() == bgr.size();

  std::vector<size_t> drawable;  // instances with a model
  std::vector<RenderInstance> valid;
  for (size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].model != nullptr && !instances[i].model->faces.empty()) {
      drawable.push_back(i);
      valid.push_back({instances[i].model, instances[i].cam_from_model});
    }
  }
  const RenderResult rendered = render(k, valid);
  if (masks != nullptr) {
    masks->visible.assign(instances.size(), cv::Mat::zeros(bgr.size(), CV_8U));
    masks->hidden.assign(instances.size(), cv::Mat::zeros(bgr.size(), CV_8U));
  }

  cv::Mat filled = out.clone();
  std::vector<cv::Mat> visible_masks(drawable.size()), hidden_masks(drawable.size());
  for (size_t d = 0; d < drawable.size(); ++d) {
    visible_masks[d] = cv::Mat::zeros(bgr.size(), CV_8U);
    hidden_masks[d] = cv::Mat::zeros(bgr.size(), CV_8U);
  }
  if (!rendered.drawn.empty()) {
    for (int v = rendered.drawn.y; v < rendered.drawn.y + rendered.drawn.height; ++v) {
      const uint16_t* id = rendered.instance_id.ptr<uint16_t>(v);
      const float* z = rendered.depth_mm.ptr<float>(v);
      const float* measured = have_depth ? depth_mm.ptr<float>(v) : nullptr;
      for (int u = rendered.drawn.x; u < rendered.drawn.x + rendered.drawn.width; ++u) {
        if (id[u] == 0) continue;
        const size_t d = id[u] - 1;
        const float m = measured != nullptr ? measured[u] : 0.0f;
        const bool hidden = std::isfinite(m) && m > 0.0f && z[u] > m + options.hidden_delta_mm;
        (hidden ? hidden_masks[d] : visible_masks[d]).at<uint8_t>(v, u) = 255;
      }
    }
  }
  for (size_t d = 0; d < drawable.size(); ++d) {
    const auto& instance = instances[drawable[d]];
    const cv::Scalar colour(instance.colour_bgr[0], instance.colour_bgr[1], instance.colour_bgr[2]);
    if (!instance.proposal) filled.setTo(colour, visible_masks[d]);
  }
  cv::addWeighted(filled, options.fill_alpha, out, 1.0 - options.fill_alpha, 0.0, out);
  const int period = std::max(2, options.hatch_period_px);
  for (size_t d = 0; d < drawable.size(); ++d) {
    const auto& instance = instances[drawable[d]];
    const cv::Vec3b colour = instance.colour_bgr;
    // Hidden parts: diagonal hatching at full colour, the image left visible between lines.
    const cv::Mat& hidden = hidden_masks[d];
    for (int v = 0; v < (instance.proposal ? 0 : hidden.rows); ++v) {
      const uint8_t* h = hidden.ptr<uint8_t>(v);
      cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
      for (int u = 0; u < hidden.cols; ++u) {
        if (h[u] != 0 && (u + v) % period == 0) o[u] = colour;
      }
    }
    const cv::Scalar line(colour[0], colour[1], colour[2]);
    if (instance.proposal) {
      drawDashedOutline(out, visible_masks[d] | hidden_masks[d], instance.selected ? kWhite : line, 2);
    } else {
      drawOutline(out, visible_masks[d], instance.selected ? kWhite : line, instance.selected ? 2 : 1);
    }
    if (!instance.label.empty()) {
      const Eigen::Vector3d centre = instance.cam_from_model * instance.model->bboxCentre().cast<double>();
      if (centre.z() > 1.0) {
        const Eigen::Vector2d c = k.project(centre);
        drawLabel(out, instance.label, {cvRound(c.x()) - 12, cvRound(c.y())}, instance.selected ? kWhite : line);
      }
    }
    if (masks != nullptr) {
      masks->visible[drawable[d]] = visible_masks[d];
      masks->hidden[drawable[d]] = hidden_masks[d];
    }
  }

  for (const auto& keypoint : keypoints) {
    const cv::Point2d p(keypoint.pixel.x(), keypoint.pixel.y());
    // Sub-pixel drawing: 4 fractional bits.
    const cv::Point fixed(cvRound(p.x * 16.0), cvRound(p.y * 16.0));
    if (keypoint.predicted) {
      const cv::Point q(cvRound(keypoint.predicted->x() * 16.0), cvRound(keypoint.predicted->y() * 16.0));
      cv::line(out, fixed, q, kPrediction, 1, cv::LINE_AA, 4);
      cv::drawMarker(out, {cvRound(keypoint.predicted->x()), cvRound(keypoint.predicted->y())}, kPrediction,
                     cv::MARKER_CROSS, 7, 1);
    }
    const cv::Scalar colour = keypoint.active ? kActive : keypoint.outlier ? kOutlier : kKeypoint;
    cv::circle(out, fixed, 5 * 16, colour, keypoint.active ? 2 : 1, cv::LINE_AA, 4);
    cv::circle(out, fixed, 1 * 16, colour, -1, cv::LINE_AA, 4);
    drawLabel(out, std::to_string(keypoint.keypoint_id), {cvRound(p.x) + 7, cvRound(p.y) - 6}, colour);
  }
  return out;
}

cv::Mat colouriseDepthDifference(const cv::Mat& difference_mm, double range_mm) {
  CV_Assert(difference_mm.type() == CV_32F);
  cv::Mat out(difference_mm.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  const double range = range_mm > 0.0 ? range_mm : 1.0;
  for (int v = 0; v < out.rows; ++v) {
    const float* d = difference_mm.ptr<float>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < out.cols; ++u) {
      if (!std::isfinite(d[u])) continue;
      const double t = std::clamp(d[u] / range, -1.0, 1.0);
      const auto fade = static_cast<uint8_t>(std::lround(255.0 * (1.0 - std::abs(t))));
      // Behind (t > 0): white to red; in front: white to blue. BGR.
      o[u] = t >= 0.0 ? cv::Vec3b(fade, fade, 255) : cv::Vec3b(255, fade, fade);
    }
  }
  return out;
}

cv::Mat depthDifferenceColourBar(int height, int width) {
  cv::Mat values(std::max(height, 2), std::max(width, 1), CV_32F);
  for (int v = 0; v < values.rows; ++v) values.row(v).setTo(1.0 - 2.0 * v / (values.rows - 1));
  return colouriseDepthDifference(values, 1.0);
}

}  // namespace lchf::annotation
