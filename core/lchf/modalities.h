#pragma once
// The two LINEMOD modalities (Hinterstoisser et al. 2011, as used by LCHF Sec. 3.1), computed
// once per image:
//   colour gradients: orientation of the strongest channel's gradient, quantised into 8 bins
//     over 180 degrees (the sign is ignored), kept where the magnitude passes a threshold, then
//     made robust by a 3x3 vote (the label most of the 9 neighbours agree on);
//   surface normals: from the depth image with the frame's own intrinsics (OpenCV's
//     cv::linemod hard-codes a focal length), quantised into 8 directions on a cone about the
//     viewing axis.
// Each label is one bit of a byte; the spread images OR the labels over a T x T neighbourhood,
// which is what makes matching tolerant to small shifts and deformations.
//
// Why by hand and not cv::linemod: its modalities are private to its holistic template matcher
// (no access to per-pixel labels at arbitrary patch positions), its normal estimator ignores the
// real intrinsics, and the scale-invariant patch test of Eq. 5 needs the labels and the depth
// per pixel.
#include <array>
#include <opencv2/core.hpp>

#include "geometry/camera.h"

namespace lchf::detector {

constexpr int kBins = 8;

struct ModalityOptions {
  double gradient_threshold = 30.0;  // minimum gradient magnitude (Sobel on 8-bit, after blur)
  int normal_step_px = 2;            // normals from points +-step pixels away
  double normal_max_jump_mm = 30.0;  // no normal across a larger depth jump
  int spread_t = 4;                  // T of the T x T spreading
  std::string validate() const;
};

struct Modalities {
  cv::Mat gradient;         // CV_8U: one bit (1 << bin) or 0
  cv::Mat normal;           // CV_8U: one bit or 0
  cv::Mat gradient_spread;  // CV_8U: OR over T x T
  cv::Mat normal_spread;    // CV_8U
  cv::Mat depth_mm;         // CV_32F, 0 = no depth (empty for RGB-only images)
  cv::Mat colour;           // CV_8UC3, the image itself (shared, not copied)
};

// `bgr` must be CV_8UC3; `depth_mm` CV_32F of the same size, or empty (RGB only: no normals).
// `with_spreads` false leaves the spread images empty: what the verification's renders need,
// whose labels are compared with the frame's spreads.
Modalities computeModalities(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                             const ModalityOptions& options = {}, bool with_spreads = true);
// The labels (no spreads) only at the pixels whose x and y are multiples of `every`, each the
// very label computeModalities gives there; 0 elsewhere. The verification reads a render's
// labels at every second pixel: computing them there only is a quarter of the normals and of
// the gradients' votes (the gradients themselves still need every pixel around).
Modalities computeLabelsEvery(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                              const ModalityOptions& options, int every);

// Gradient bins (8 over 180 degrees) for an orientation in radians.
int gradientBin(double angle_rad);
// gradientBin(atan2(gy, gx)) without the atan2 (what computeModalities uses per pixel).
int gradientBinOf(float gx, float gy);
// Normal bins: the 8 cone directions (unit, camera frame, pointing towards the camera).
const std::array<cv::Vec3f, kBins>& normalDirections();
int normalBin(const cv::Vec3f& unit_normal);

// response[modality][bin][spread byte]: the best similarity between `bin` and any label set in
// the byte, in [0, 1]. Not the plain cosine of Eq. 3: with 8 bins the cosine gives a label
// 0.92 for its neighbour and 0.64 on average for a random one, so every patch looks like
// every other (a cup template scores nearly 1 on a carton). LINEMOD's own table
// (Hinterstoisser et al., 4 for the same bin, 1 for a neighbour, 0 otherwise) keeps the
// tolerance to one bin of error and makes random labels score 0.19; normals use the same
// table around their cone.
struct ResponseTable {
  float gradient[kBins][256];
  float normal[kBins][256];
};
const ResponseTable& responseTable();

}  // namespace lchf::detector
