#include "eval/matching.h"

#include <algorithm>

namespace lchf::eval {

PrSummary precisionRecall(const std::vector<ImageMatch>& images) {
  struct Scored {
    double score;
    bool tp;
  };
  std::vector<Scored> all;
  long relevant = 0;
  for (const ImageMatch& im : images) {
    relevant += im.relevant_gt;
    for (const MatchedDetection& d : im.detections) {
      if (!d.dont_care) all.push_back({d.detection.score, d.true_positive});
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
  PrSummary s;
  long tp = 0, fp = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    (all[i].tp ? tp : fp) += 1;
    // One point per distinct threshold: after the last detection of a given score.
    if (i + 1 < all.size() && all[i + 1].score == all[i].score) continue;
    const double precision = static_cast<double>(tp) / static_cast<double>(tp + fp);
    const double recall = relevant > 0 ? static_cast<double>(tp) / relevant : 0.0;
    s.curve.push_back({all[i].score, precision, recall});
    const double f1 = precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
    if (f1 > s.best_f1) {
      s.best_f1 = f1;
      s.best_threshold = all[i].score;
      s.precision_at_best = precision;
      s.recall_at_best = recall;
    }
  }
  return s;
}

}  // namespace lchf::eval
