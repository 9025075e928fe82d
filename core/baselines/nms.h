#pragma once
// Non-maximum suppression of pose detections by the distance of their translations.
#include <algorithm>
#include <vector>

namespace lchf::baselines {

// Keeps, best first by `score_of`, the detections whose translation is at least `radius_mm`
// from every kept one, at most `max_kept`.
template <typename Detection, typename ScoreFn>
std::vector<Detection> suppressNonMaxima(std::vector<Detection> all, double radius_mm, ScoreFn&& score_of, int max_kept) {
  std::stable_sort(all.begin(), all.end(), [&](const Detection& a, const Detection& b) { return score_of(a) > score_of(b); });
  std::vector<Detection> kept;
  for (Detection& d : all) {
    if (static_cast<int>(kept.size()) >= max_kept) break;
    const bool near = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return (k.cam_from_model.translation - d.cam_from_model.translation).norm() < radius_mm;
    });
    if (!near) kept.push_back(std::move(d));
  }
  return kept;
}

}  // namespace lchf::baselines
