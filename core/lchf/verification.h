#pragma once
// Beyond the paper: how well an object's mesh rendered at a pose explains an RGB-D image, in
// [0, 1]: the product of
//  - depth: of the rendered pixels with a measurement, the fraction within tolerance,
//    counting measurements in front (an occluder) as neither for nor against and behind
//    (seeing through where the object should be) as against;
//  - appearance: half LINEMOD's holistic test on the render (the mean response of the
//    rendered gradient and normal labels against the image's spread labels at the same
//    pixels), half LINEMOD's colour check (chromaticity agreement where the depth agrees).
// Depth alone cannot tell a cup's handle side (a few percent of its pixels); the edges and
// colours can. The detector scores its rotation candidates with it.
#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "lchf/modalities.h"
#include "model/object_model.h"
#include "render/rasterizer.h"

namespace lchf::detector {

// `image` holds the frame's modalities (with the given options), depth and colour; `buffer`
// is reused between calls (one per thread).
// `explained` (optional): the number of rendered pixels whose measured depth agrees, i.e. how
// much of the image the pose explains (for choosing among the candidates of one place).
double verificationScore(const ObjectModel& model, const Rigid3d& cam_from_model, const Modalities& image,
                         const Intrinsics& intrinsics, const ModalityOptions& modalities, double tolerance_mm,
                         RenderResult* buffer, long* explained = nullptr);

// Sets to 255 in `mask` (CV_8U, the image's size) the pixels the pose explains: rendered, with
// a measured depth within `tolerance_mm` of the render's. Returns how many there are and, in
// `already` (optional), how many of them were set in `mask` before.
long markExplainedPixels(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                         const Intrinsics& intrinsics, double tolerance_mm, RenderResult* buffer, cv::Mat* mask,
                         long* already = nullptr);

}  // namespace lchf::detector
