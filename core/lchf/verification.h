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
// The same from a render of the pose made already with verificationRenderOptions().
RenderOptions verificationRenderOptions();  // with colour
double verificationScoreOf(const RenderResult& render, const Modalities& image, const Intrinsics& intrinsics,
                           const ModalityOptions& modalities, double tolerance_mm, long* explained = nullptr);

// Beyond the paper: how much the pose's silhouette stands out of the measured depth, and how
// much of the object the depth confirms.
// contrast: a real object is seen against what lies behind it; a pose laid into a continuous
// surface (a mesh fitted into a wall, a box or a heap of clutter) is not. Of the measured pixels
// in a ring 2 to 5 pixels outside the rendered silhouette, the share behind the silhouette (the
// farthest rendered depth within 6 pixels) by more than the tolerance; pixels nearer than that
// by more than three tolerances are an occluder's and count for neither, nor do pixels without
// depth. -1 when fewer than `min_pixels` ring pixels can be judged (nothing to say).
// explained: of all rendered pixels, the share whose measured depth is within the tolerance.
// True poses stand out clearly and false detections on real clutter hardly at all, so a
// threshold between them (DetectorOptions::verification.min_silhouette_contrast) separates them
// (bench/verification_diagnosis; docs/detector.md, "Tried and measured").
struct SilhouetteEvidence {
  double contrast = -1.0;
  double explained = 0.0;
};
SilhouetteEvidence silhouetteEvidence(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                                      const Intrinsics& intrinsics, double tolerance_mm, RenderResult* buffer,
                                      long min_pixels = 20);

// L1 distance of two colours' chromaticities (b, g, r) / (1 + b + g + r), in [0, 2).
float chromaticityDistance(const cv::Vec3b& a, const cv::Vec3b& b);

// The colour part of verificationScore alone, on a render made with colour: of every second
// rendered pixel (both ways) whose measured depth is within the tolerance, the share whose
// chromaticity is within the verification's tolerance (0.08) of `colour`'s; -1 when there are none.
double colourAgreement(const RenderResult& render, const cv::Mat& colour, const cv::Mat& depth_mm, double tolerance_mm);

// The depth part of verificationScore alone, from a render without colour: `fraction` is an
// upper bound of the whole score (the appearance factor is at most 1), `explained` the same
// count verificationScore gives. The detector scores the appearance only of candidates whose
// bound can still win (early rejection: the appearance is most of the cost).
struct DepthAgreement {
  double fraction = 0.0;
  long explained = 0;
};
DepthAgreement depthAgreement(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                              const Intrinsics& intrinsics, double tolerance_mm, RenderResult* buffer);
// The same from a render of the pose made already (its depth).
DepthAgreement depthAgreementOf(const RenderResult& render, const cv::Mat& depth_mm, double tolerance_mm);

// Sets to 255 in `mask` (CV_8U, the image's size) the pixels the pose explains: rendered, with
// a measured depth within `tolerance_mm` of the render's. Returns how many there are and, in
// `already` (optional), how many of them were set in `mask` before.
long markExplainedPixels(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                         const Intrinsics& intrinsics, double tolerance_mm, RenderResult* buffer, cv::Mat* mask,
                         long* already = nullptr);

}  // namespace lchf::detector
