#pragma once
// False-colour pictures of the detector's per-pixel maps (Hough votes, foreground
// probability), shared by the studio's inspector, `lchf detect --trace` and the presentation
// export, so what is exported is exactly what is shown.
#include <opencv2/core.hpp>

namespace lchf {

// `values` CV_32F mapped linearly from [0, max_value] to the inferno colour map (black to
// yellow); values above max_value saturate. BGR.
cv::Mat colouriseHeat(const cv::Mat& values, double max_value);

// base x (1 - alpha) + overlay x alpha, per pixel (both CV_8UC3 of one size).
cv::Mat blendOver(const cv::Mat& base, const cv::Mat& overlay, double alpha);

// The maximum of a CV_32F map (0 for an empty or all-negative map): the vote map's scale.
double mapMaximum(const cv::Mat& values);

}  // namespace lchf
