#pragma once
// Writes a detection's per-iteration trace as images and JSON (lchf detect --trace, and the
// studio's export): per iteration the vote map and the foreground probability as false-colour
// PNGs plus their raw values as 16-bit PNGs, the consensus masks, and trace.json with the
// hypotheses (pose, score, validity, first iteration) and the trees that voted.
#include <filesystem>

#include "lchf/detector.h"

namespace lchf::detector {

void writeTrace(const std::filesystem::path& dir, const DetectionResult& result, const cv::Mat& colour_bgr);

}  // namespace lchf::detector
