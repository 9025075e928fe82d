#pragma once
// Alpha-blended instance overlays on a colour image, shared by the studio, trace export and
// presentation video (so what is exported is what is shown).
#include <opencv2/core.hpp>
#include <vector>

namespace lchf {

// A distinct, stable colour for an index (golden-ratio hue steps), BGR.
cv::Vec3b paletteColour(int index);
// An object's colour: the palette colour of its position among the dataset's object ids, so
// the studio, previews and exports colour each object the same way.
cv::Vec3b objectColour(const std::vector<int>& object_ids, int obj_id);

// Blends colours[k] over `bgr` where instance_id == k + 1 and visible[k] is true, with `alpha`,
// and draws a one-pixel outline at full colour. `visible` may be shorter than the id range
// (missing entries count as visible).
cv::Mat blendInstances(const cv::Mat& bgr, const cv::Mat& instance_id,
                       const std::vector<cv::Vec3b>& colours, const std::vector<bool>& visible,
                       double alpha = 0.45);

// A false-colour image of depth (turbo colour map) between min_mm and max_mm; black = no depth.
cv::Mat colouriseDepth(const cv::Mat& depth_mm, double min_mm, double max_mm);
// The 2nd and 98th percentiles of the valid depths, for a colour map that ignores outliers.
std::pair<double, double> robustDepthRange(const cv::Mat& depth_mm);

}  // namespace lchf
