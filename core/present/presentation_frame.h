#pragma once
// One frame of the presentation mode: the colour image with the detections drawn on it
// (meshes, axes, labels), optionally the foreground probability over it or beside it, and a
// caption. Composed here, not in the widget, so the full-screen playback and the exported
// video are the same pictures.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dataset/dataset.h"
#include "lchf/detect_frame.h"

namespace lchf {

enum class PresentationLayout {
  kColour,               // the image with detections only
  kSideBySide,           // detections | foreground probability
  kForegroundOverlay,    // detections with the foreground probability blended over the image
};

struct PresentationOptions {
  PresentationLayout layout = PresentationLayout::kColour;
  bool axes = true;
  bool labels = true;
  bool caption = true;              // "scene 1  image 12  3 detections  45 ms"
  double foreground_alpha = 0.5;    // kForegroundOverlay
  std::string validate() const;
};

PresentationLayout parseLayout(const std::string& name);  // "colour", "side-by-side", "overlay"
std::string layoutName(PresentationLayout layout);

// Valid hypotheses of `detection` (the final ones) drawn over `frame`. `models` gives meshes;
// `object_ids` all of the dataset's ids (for each object's stable colour).
cv::Mat composePresentationFrame(const Frame& frame, const detector::FrameDetection& detection,
                                 const detector::ModelLookup& models, const std::vector<int>& object_ids,
                                 const PresentationOptions& options);

// The per-pixel maximum over objects of each object's final foreground probability: the
// picture of "where the detector thinks objects are". Empty when nothing was traced.
cv::Mat combinedForeground(const detector::FrameDetection& detection);

}  // namespace lchf
