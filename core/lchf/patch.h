#pragma once
// Scale-invariant LINEMOD patches (LCHF Sec. 3.1, Eq. 2-5).
//
// A patch is centred on a pixel c with depth D(c). Its side is a fraction of the object's size
// in millimetres, converted to pixels through the depth at the centre (Eq. 5): the feature
// offsets r are stored in millimetres on the plane at D(c), so the same template applies at
// every distance. Each feature keeps its quantised label and the depth difference
// D(c) - D(r) for the z-check of Eq. 4.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "lchf/modalities.h"

namespace lchf::detector {

enum class Modality : uint8_t { kGradient = 0, kNormal = 1 };

// Which features a patch uses: the paper's modality study (RGB, depth, RGB-D).
enum class FeatureSet : uint8_t { kRgbD = 0, kRgbOnly = 1, kDepthOnly = 2 };

struct PatchFeature {
  float dx_mm = 0.0f, dy_mm = 0.0f;  // offset from the centre, millimetres at the centre's depth
  float dz_mm = 0.0f;                // D(c) - D(r)
  Modality modality = Modality::kGradient;
  uint8_t bin = 0;
};

struct PatchTemplate {
  std::vector<PatchFeature> features;
};

struct PatchOptions {
  double side_mm = 100.0;          // patch side in mm (the detector sets fraction x object size)
  int gradient_features = 20;      // per patch, on the object's contour
  int normal_features = 20;        // per patch, on the object's body
  double z_check_mm = 30.0;        // tolerance of the z-check (Eq. 4); 0 turns it off (0 to 10,000)
  FeatureSet feature_set = FeatureSet::kRgbD;
  std::string validate() const;
};

// Picks the features of a training patch centred at `centre` in a rendered view:
// gradient labels within 2 px of the silhouette (the contour) and normal labels inside it
// (at least 2 px from the contour), each spread evenly over the patch by farthest-point
// selection. `mask` is the object's mask in the view (CV_8U). Returns an empty template when
// the centre has no depth.
PatchTemplate extractTemplate(const Modalities& view, const cv::Mat& mask, const Intrinsics& intrinsics,
                              cv::Point centre, const PatchOptions& options);

// S(X, T) of Eq. 5 for the test patch centred at `centre` of `image`, normalised to [0, 1] by
// the number of features. Features falling outside the image score 0.
float patchSimilarity(const PatchTemplate& templ, const Modalities& image, const Intrinsics& intrinsics,
                      cv::Point centre, const PatchOptions& options);

// Whether S(X, T) > tau, exactly as patchSimilarity() would decide, but stopping as soon as
// the remaining features can no longer change the answer (every response is in [0, 1]).
// What a tree's descent needs; several times faster than the full sum on average.
bool patchSimilarityExceeds(const PatchTemplate& templ, const Modalities& image, const Intrinsics& intrinsics,
                            cv::Point centre, const PatchOptions& options, float tau);

// A feature's pixel offset from its millimetre offset: rounded to the nearest integer (halves
// away from zero) without a libm call, the same in the reference sum and the packed probe (this
// sits in the innermost loop of training and inference).
inline int roundToInt(float v) { return static_cast<int>(v + (v >= 0.0f ? 0.5f : -0.5f)); }

// The patch side in pixels at depth z (Eq. 5's normalisation).
inline double patchSidePx(double side_mm, double focal_px, double z_mm) { return side_mm * focal_px / z_mm; }

}  // namespace lchf::detector
