#include "lchf/verification.h"

#include <bit>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace lchf::detector {

namespace {

constexpr float kChromaTolerance = 0.08f;

// Of the rendered pixels with a measurement: within tolerance, and behind it (seeing through).
struct DepthCounts {
  long inliers = 0, against = 0;
  double fraction() const {
    return inliers + against > 0 ? static_cast<double>(inliers) / static_cast<double>(inliers + against) : 0.0;
  }
};

DepthCounts countDepth(const RenderResult& render, const cv::Mat& depth_mm, float tol) {
  DepthCounts counts;
  const cv::Rect box = render.drawn;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const float* rendered = render.depth_mm.ptr<float>(y);
    const float* measured = depth_mm.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!(rendered[x] > 0.0f) || !(measured[x] > 0.0f)) continue;
      const float d = measured[x] - rendered[x];
      if (std::abs(d) <= tol) ++counts.inliers;
      else if (d > tol) ++counts.against;
    }
  }
  return counts;
}

}  // namespace

DepthAgreement depthAgreement(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                              const Intrinsics& k, double tolerance_mm, RenderResult* buffer) {
  renderInto(k, {{&model, cam_from_model}}, RenderOptions{}, buffer);
  return depthAgreementOf(*buffer, depth_mm, tolerance_mm);
}

DepthAgreement depthAgreementOf(const RenderResult& render, const cv::Mat& depth_mm, double tolerance_mm) {
  if (render.drawn.area() == 0) return {};
  const DepthCounts counts = countDepth(render, depth_mm, static_cast<float>(tolerance_mm));
  return {counts.fraction(), counts.inliers};
}

float chromaticityDistance(const cv::Vec3b& a, const cv::Vec3b& b) {
  const float sa = 1.0f + a[0] + a[1] + a[2], sb = 1.0f + b[0] + b[1] + b[2];
  return std::abs(a[0] / sa - b[0] / sb) + std::abs(a[1] / sa - b[1] / sb) + std::abs(a[2] / sa - b[2] / sb);
}

double colourAgreement(const RenderResult& render, const cv::Mat& colour, const cv::Mat& depth_mm, double tolerance_mm) {
  const cv::Rect box = render.drawn;
  const float tol = static_cast<float>(tolerance_mm);
  long colour_match = 0, colour_total = 0;
  for (int y = box.y; y < box.y + box.height; y += 2) {
    for (int x = box.x; x < box.x + box.width; x += 2) {
      const float rz = render.depth_mm.at<float>(y, x), mz = depth_mm.at<float>(y, x);
      if (!(rz > 0.0f) || !(mz > 0.0f) || std::abs(mz - rz) > tol) continue;
      colour_match += chromaticityDistance(render.colour.at<cv::Vec3b>(y, x), colour.at<cv::Vec3b>(y, x)) < kChromaTolerance;
      ++colour_total;
    }
  }
  return colour_total > 0 ? static_cast<double>(colour_match) / colour_total : -1.0;
}

RenderOptions verificationRenderOptions() {
  RenderOptions options;
  options.want_colour = true;
  return options;
}

double verificationScore(const ObjectModel& model, const Rigid3d& pose, const Modalities& image, const Intrinsics& k,
                         const ModalityOptions& modalities, double tolerance_mm, RenderResult* buffer, long* explained) {
  renderInto(k, {{&model, pose}}, verificationRenderOptions(), buffer);
  return verificationScoreOf(*buffer, image, k, modalities, tolerance_mm, explained);
}

double verificationScoreOf(const RenderResult& render, const Modalities& image, const Intrinsics& k,
                           const ModalityOptions& modalities, double tolerance_mm, long* explained) {
  const cv::Rect box = render.drawn;
  if (explained != nullptr) *explained = 0;
  if (box.area() == 0) return 0.0;
  const float tol = static_cast<float>(tolerance_mm);
  const DepthCounts counts = countDepth(render, image.depth_mm, tol);
  if (explained != nullptr) *explained = counts.inliers;
  const double depth = counts.fraction();
  // Appearance on the render's own crop (cheap: the object's box only).
  const cv::Rect crop = (box + cv::Size(4, 4) - cv::Point(2, 2)) & cv::Rect(0, 0, k.width, k.height);
  // Rendered features the image cannot show: where a measured surface lies in front of the
  // render (an occluder), widened by two pixels so the outline of the hidden part goes too.
  // Counting them would let a pose score by where it puts the parts an occluder hides (a cup's
  // handle turned behind a neighbour gained or lost appearance there, and the rotations that
  // hide the handle no longer tied).
  cv::Mat hidden(crop.size(), CV_8U);
  for (int y = 0; y < crop.height; ++y) {
    const float* rendered = render.depth_mm.ptr<float>(y + crop.y) + crop.x;
    const float* measured = image.depth_mm.ptr<float>(y + crop.y) + crop.x;
    uint8_t* h = hidden.ptr<uint8_t>(y);
    for (int x = 0; x < crop.width; ++x) h[x] = rendered[x] > 0.0f && measured[x] > 0.0f && rendered[x] - measured[x] > tol;
  }
  cv::dilate(hidden, hidden, cv::Mat(), cv::Point(-1, -1), 2);
  Intrinsics kc = k;
  kc.cx -= crop.x, kc.cy -= crop.y, kc.width = crop.width, kc.height = crop.height;
  // The labels at every second pixel, which is all the loop below reads.
  const Modalities rendered = computeLabelsEvery(render.colour(crop).clone(), render.depth_mm(crop).clone(), kc, modalities, 2);
  const ResponseTable& lut = responseTable();
  double sum = 0.0;
  long n = 0;
  for (int y = 0; y < crop.height; y += 2) {
    for (int x = 0; x < crop.width; x += 2) {
      if (hidden.at<uint8_t>(y, x)) continue;
      const uint8_t g = rendered.gradient.at<uint8_t>(y, x), nn = rendered.normal.at<uint8_t>(y, x);
      if (g) sum += lut.gradient[std::countr_zero(g)][image.gradient_spread.at<uint8_t>(y + crop.y, x + crop.x)], ++n;
      if (nn) sum += lut.normal[std::countr_zero(nn)][image.normal_spread.at<uint8_t>(y + crop.y, x + crop.x)], ++n;
    }
  }
  const double appearance = n > 0 ? sum / static_cast<double>(n) : 0.0;
  // Colour, as LINEMOD's final colour check: on pixels where the depth agrees, the fraction
  // whose chromaticity (r, g, b) / (r + g + b) matches the render's within kChromaTolerance.
  // Gradients are orientation-only (mod 180 degrees), so a box turned half a turn looks the
  // same to them; a red button on the wrong side does not look the same to this.
  // The tolerance against real cameras (bench/colour_gap, the meshes rendered at the true
  // pose): real frames match the renders' chromaticity far less closely than our own
  // composites do, and a wider tolerance would forgive that; yet a wider one lowered the
  // detector's accuracy and let more false detections on real clutter through: colour still
  // separates more than it loses, so 0.08 (docs/detector.md, "Tried and measured").
  const double matching = image.colour.empty() ? -1.0 : colourAgreement(render, image.colour, image.depth_mm, tolerance_mm);
  const double colour = matching >= 0.0 ? matching : appearance;
  return depth * (0.5 * appearance + 0.5 * colour);
}

SilhouetteEvidence silhouetteEvidence(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                                      const Intrinsics& k, double tolerance_mm, RenderResult* buffer, long min_pixels) {
  RenderResult& render = *buffer;
  renderInto(k, {{&model, cam_from_model}}, RenderOptions{}, &render);
  SilhouetteEvidence evidence;
  if (render.drawn.area() == 0) return evidence;
  // Work on the drawn box widened by the ring and the reference window only.
  const int margin = 8;
  const cv::Rect crop = (render.drawn + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) &
                        cv::Rect(0, 0, k.width, k.height);
  const cv::Mat rendered = render.depth_mm(crop);
  const cv::Mat measured = depth_mm(crop);
  const cv::Mat silhouette = rendered > 0.0f;
  cv::Mat outer, inner, farthest;
  cv::dilate(silhouette, outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, {11, 11}));
  cv::dilate(silhouette, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::dilate(rendered, farthest, cv::getStructuringElement(cv::MORPH_ELLIPSE, {13, 13}));
  const float tol = static_cast<float>(tolerance_mm);
  long behind = 0, level = 0, drawn = 0, agreeing = 0;
  for (int y = 0; y < crop.height; ++y) {
    const uint8_t* o = outer.ptr<uint8_t>(y);
    const uint8_t* i = inner.ptr<uint8_t>(y);
    const float* r = rendered.ptr<float>(y);
    const float* m = measured.ptr<float>(y);
    const float* ref = farthest.ptr<float>(y);
    for (int x = 0; x < crop.width; ++x) {
      if (r[x] > 0.0f) {
        ++drawn;
        agreeing += m[x] > 0.0f && std::abs(m[x] - r[x]) <= tol;
      }
      if (!o[x] || i[x] || !(m[x] > 0.0f) || !(ref[x] > 0.0f)) continue;
      if (m[x] > ref[x] + tol) ++behind;
      else if (m[x] > ref[x] - 3.0f * tol) ++level;
    }
  }
  evidence.explained = drawn > 0 ? static_cast<double>(agreeing) / static_cast<double>(drawn) : 0.0;
  if (behind + level >= min_pixels) evidence.contrast = static_cast<double>(behind) / static_cast<double>(behind + level);
  return evidence;
}

long markExplainedPixels(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                         const Intrinsics& k, double tolerance_mm, RenderResult* buffer, cv::Mat* mask, long* already) {
  RenderResult& render = *buffer;
  renderInto(k, {{&model, cam_from_model}}, RenderOptions{}, &render);
  const cv::Rect box = render.drawn;
  long explained = 0, before = 0;
  const float tol = static_cast<float>(tolerance_mm);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const float* rendered = render.depth_mm.ptr<float>(y);
    const float* measured = depth_mm.ptr<float>(y);
    uint8_t* m = mask->ptr<uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!(rendered[x] > 0.0f) || !(measured[x] > 0.0f) || std::abs(measured[x] - rendered[x]) > tol) continue;
      ++explained;
      before += m[x] != 0;
      m[x] = 255;
    }
  }
  if (already != nullptr) *already = before;
  return explained;
}

}  // namespace lchf::detector
