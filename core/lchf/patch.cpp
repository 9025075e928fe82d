#include "lchf/patch.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "lchf/train_option_table.h"

namespace lchf::detector {

std::string PatchOptions::validate() const {
  if (!(side_mm > 0.0)) return "side_mm: must be positive";
  if (std::string e = validateByTable(patchOptionTable(), *this); !e.empty()) return e;
  if (gradient_features + normal_features == 0) return "gradient_features + normal_features: at least one feature";
  return "";
}

namespace {

struct Candidate {
  cv::Point p;
  uint8_t bin;
};

// Greedy farthest-point selection: spreads `count` features evenly over the candidates.
std::vector<Candidate> spreadEvenly(const std::vector<Candidate>& candidates, int count, cv::Point centre) {
  std::vector<Candidate> chosen;
  if (candidates.empty() || count <= 0) return chosen;
  std::vector<double> dist(candidates.size(), 1e18);
  // Start with the candidate nearest the centre: deterministic and central.
  size_t next = 0;
  double best = 1e18;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double d = cv::norm(candidates[i].p - centre);
    if (d < best) best = d, next = i;
  }
  for (int k = 0; k < count && k < static_cast<int>(candidates.size()); ++k) {
    chosen.push_back(candidates[next]);
    const cv::Point last = candidates[next].p;
    double far = -1.0;
    for (size_t i = 0; i < candidates.size(); ++i) {
      const cv::Point d = candidates[i].p - last;
      dist[i] = std::min(dist[i], double(d.x) * d.x + double(d.y) * d.y);
      if (dist[i] > far) far = dist[i], next = i;
    }
    if (far <= 0.0) break;
  }
  return chosen;
}

}  // namespace

PatchTemplate extractTemplate(const Modalities& view, const cv::Mat& mask, const Intrinsics& k, cv::Point centre,
                              const PatchOptions& options) {
  PatchTemplate t;
  if (view.depth_mm.empty()) return t;
  const float zc = view.depth_mm.at<float>(centre);
  if (!(zc > 0.0f)) return t;
  const int half = static_cast<int>(patchSidePx(options.side_mm, k.fx, zc) / 2.0);
  const cv::Rect box = cv::Rect(centre.x - half, centre.y - half, 2 * half + 1, 2 * half + 1) &
                       cv::Rect(0, 0, mask.cols, mask.rows);
  // Distance to the silhouette, inside the mask: contour = within 2 px, body = beyond.
  cv::Mat inside_dist;
  cv::distanceTransform(mask(box), inside_dist, cv::DIST_L2, 3);
  std::vector<Candidate> contour, body;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      const float d = inside_dist.at<float>(y - box.y, x - box.x);
      if (d <= 0.0f || !(view.depth_mm.at<float>(y, x) > 0.0f)) continue;
      const uint8_t g = view.gradient.at<uint8_t>(y, x), n = view.normal.at<uint8_t>(y, x);
      if (g && d <= 2.0f) contour.push_back({{x, y}, static_cast<uint8_t>(std::countr_zero(g))});
      if (n && d > 2.0f) body.push_back({{x, y}, static_cast<uint8_t>(std::countr_zero(n))});
    }
  }
  const bool use_gradients = options.feature_set != FeatureSet::kDepthOnly;
  const bool use_normals = options.feature_set != FeatureSet::kRgbOnly;
  auto add = [&](const std::vector<Candidate>& picked, Modality m) {
    for (const Candidate& c : picked) {
      PatchFeature f;
      f.dx_mm = static_cast<float>((c.p.x - centre.x) * zc / k.fx);
      f.dy_mm = static_cast<float>((c.p.y - centre.y) * zc / k.fy);
      f.dz_mm = zc - view.depth_mm.at<float>(c.p);
      f.modality = m;
      f.bin = c.bin;
      t.features.push_back(f);
    }
  };
  // When one modality runs short, the other takes its share so patches keep their strength.
  int n_grad = use_gradients ? options.gradient_features : 0;
  int n_norm = use_normals ? options.normal_features : 0;
  if (use_normals && static_cast<int>(contour.size()) < n_grad) n_norm += n_grad - static_cast<int>(contour.size());
  if (use_gradients && static_cast<int>(body.size()) < n_norm) n_grad += n_norm - static_cast<int>(body.size());
  if (use_gradients) add(spreadEvenly(contour, n_grad, centre), Modality::kGradient);
  if (use_normals) add(spreadEvenly(body, n_norm, centre), Modality::kNormal);
  return t;
}

namespace {


// Visits the features' responses in order; `visit(response, remaining_after)` returns false to
// stop. Returns false when the patch has no depth at its centre.
template <typename Visit>
bool forEachResponse(const PatchTemplate& templ, const Modalities& image, const Intrinsics& k, cv::Point centre,
                     const PatchOptions& options, Visit&& visit) {
  // The patch scale comes from the depth at its centre (Eq. 5): no depth, no patch.
  if (image.depth_mm.empty()) return false;
  const float zc = image.depth_mm.at<float>(centre);
  if (!(zc > 0.0f)) return false;
  const ResponseTable& lut = responseTable();
  const float sx = static_cast<float>(k.fx) / zc, sy = static_cast<float>(k.fy) / zc;
  const float tolerance = static_cast<float>(options.z_check_mm);
  const int w = image.gradient_spread.cols, h = image.gradient_spread.rows;
  const size_t n = templ.features.size();
  for (size_t i = 0; i < n; ++i) {
    const PatchFeature& f = templ.features[i];
    const int x = centre.x + roundToInt(f.dx_mm * sx);
    const int y = centre.y + roundToInt(f.dy_mm * sy);
    float response = 0.0f;
    if (x >= 0 && y >= 0 && x < w && y < h) {
      // Eq. 4: the depth profile must agree, or background features would match (Fig. 4).
      bool depth_ok = true;
      if (tolerance > 0.0f) {
        const float zr = image.depth_mm.ptr<float>(y)[x];
        depth_ok = zr > 0.0f && std::abs((zc - zr) - f.dz_mm) < tolerance;
      }
      if (depth_ok) {
        response = f.modality == Modality::kGradient ? lut.gradient[f.bin][image.gradient_spread.ptr<uint8_t>(y)[x]]
                                                     : lut.normal[f.bin][image.normal_spread.ptr<uint8_t>(y)[x]];
      }
    }
    if (!visit(response, n - 1 - i)) break;
  }
  return true;
}

}  // namespace

float patchSimilarity(const PatchTemplate& templ, const Modalities& image, const Intrinsics& k, cv::Point centre,
                      const PatchOptions& options) {
  if (templ.features.empty()) return 0.0f;
  float sum = 0.0f;
  const bool ok = forEachResponse(templ, image, k, centre, options, [&](float r, size_t) {
    sum += r;
    return true;
  });
  return ok ? sum / static_cast<float>(templ.features.size()) : 0.0f;
}

bool patchSimilarityExceeds(const PatchTemplate& templ, const Modalities& image, const Intrinsics& k, cv::Point centre,
                            const PatchOptions& options, float tau) {
  if (templ.features.empty()) return 0.0f > tau;
  // Decide on the same float sum as patchSimilarity: accumulate in the same order and only
  // stop when the outcome is certain whatever the remaining responses are (each in [0, 1]);
  // a margin of 1e-4 keeps rounding from deciding differently near the threshold.
  const float n = static_cast<float>(templ.features.size());
  float sum = 0.0f;
  bool decided = false, result = false;
  const bool ok = forEachResponse(templ, image, k, centre, options, [&](float r, size_t remaining) {
    sum += r;
    if (sum / n > tau + 1e-4f) {
      decided = true, result = true;
      return false;
    }
    if ((sum + static_cast<float>(remaining)) / n < tau - 1e-4f) {
      decided = true, result = false;
      return false;
    }
    return true;
  });
  if (!ok) return 0.0f > tau;
  return decided ? result : sum / n > tau;
}

}  // namespace lchf::detector
