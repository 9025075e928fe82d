#include "present/presentation_frame.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "render/heat_map.h"
#include "render/hypothesis_overlay.h"
#include "render/overlay.h"

namespace lchf {

std::string PresentationOptions::validate() const {
  if (!std::isfinite(foreground_alpha) || foreground_alpha < 0.0 || foreground_alpha > 1.0) {
    return "foreground_alpha must be in [0, 1]";
  }
  return {};
}

PresentationLayout parseLayout(const std::string& name) {
  if (name == "colour") return PresentationLayout::kColour;
  if (name == "side-by-side") return PresentationLayout::kSideBySide;
  if (name == "overlay") return PresentationLayout::kForegroundOverlay;
  throw std::invalid_argument("layout must be colour, side-by-side or overlay, not '" + name + "'");
}

std::string layoutName(PresentationLayout layout) {
  switch (layout) {
    case PresentationLayout::kSideBySide: return "side-by-side";
    case PresentationLayout::kForegroundOverlay: return "overlay";
    case PresentationLayout::kColour: break;
  }
  return "colour";
}

cv::Mat combinedForeground(const detector::FrameDetection& detection) {
  cv::Mat combined;
  for (const auto& object : detection.objects) {
    if (object.result.trace.empty()) continue;
    const cv::Mat& p = object.result.trace.back().foreground_probability;
    if (p.empty()) continue;
    combined = combined.empty() ? p.clone() : cv::max(combined, p);
  }
  return combined;
}

cv::Mat composePresentationFrame(const Frame& frame, const detector::FrameDetection& detection,
                                 const detector::ModelLookup& models, const std::vector<int>& object_ids,
                                 const PresentationOptions& options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  const cv::Mat foreground = combinedForeground(detection);
  cv::Mat base = frame.colour;
  if (options.layout == PresentationLayout::kForegroundOverlay && !foreground.empty()) {
    base = blendOver(frame.colour, colouriseHeat(foreground, 1.0), options.foreground_alpha);
  }
  std::vector<HypothesisDrawing> drawings;
  std::vector<std::shared_ptr<const ObjectModel>> keep_alive;
  int shown = 0;
  for (const auto& object : detection.objects) {
    const auto model = models ? models(object.obj_id) : nullptr;
    if (!model) continue;
    keep_alive.push_back(model);
    for (const auto& h : object.result.hypotheses) {
      if (!h.valid) continue;
      char label[48];
      std::snprintf(label, sizeof label, "obj %d  %.2f", h.obj_id, h.score);
      drawings.push_back({model.get(), h.cam_from_model, objectColour(object_ids, h.obj_id), true, false,
                          options.labels ? label : ""});
      ++shown;
    }
  }
  HypothesisStyle style;
  style.axes = options.axes;
  style.labels = options.labels;
  cv::Mat out = drawHypotheses(base, frame.camera.intrinsics, drawings, style);
  if (options.layout == PresentationLayout::kSideBySide) {
    const cv::Mat right = foreground.empty() ? cv::Mat(frame.colour.size(), CV_8UC3, cv::Scalar(0, 0, 0))
                                             : colouriseHeat(foreground, 1.0);
    cv::hconcat(out, right, out);
  }
  if (options.caption) {
    char caption[128];
    std::snprintf(caption, sizeof caption, "scene %d  image %d  %d detection%s  %.0f ms", frame.scene_id, frame.im_id,
                  shown, shown == 1 ? "" : "s", detection.seconds * 1e3);
    cv::rectangle(out, {0, out.rows - 26}, {out.cols, out.rows}, {0, 0, 0}, cv::FILLED);
    cv::putText(out, caption, {8, out.rows - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {235, 235, 235}, 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace lchf
