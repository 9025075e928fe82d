#pragma once
// Multi-instance matching of detections to ground truth (the paper's protocol, Sec. 4):
// per image and object, detections sorted by score are matched one-to-one and greedily to the
// ground-truth instances they are correct for (pose error <= k_m x diameter). Ground-truth
// instances less visible than `min_visib_fract` are "don't care": matching one is neither a
// true nor a false positive, missing one is not a false negative.
#include <map>
#include <vector>

#include "dataset/bop_types.h"
#include "dataset/results_csv.h"
#include "eval/vsd.h"

namespace lchf::eval {

enum class PoseMetric { kAddAdi, kVsd };

struct MatchOptions {
  double k_m = 0.15;            // correct if error <= k_m x diameter (0.1 for LINEMOD-style reports)
  double min_visib_fract = 0.1; // below this, a ground-truth instance is "don't care"
  // kVsd: the error is the Visible Surface Discrepancy (eval/vsd.h), correct below
  // vsd.threshold; k_m is then unused.
  PoseMetric metric = PoseMetric::kAddAdi;
  VsdOptions vsd;
  // The error at which a match counts.
  double limit(double diameter) const { return metric == PoseMetric::kVsd ? vsd.threshold : k_m * diameter; }
};

struct GtForMatching {
  GtInstance instance;
  double visib_fract = 1.0;
};

struct MatchedDetection {
  ResultRow detection;
  bool true_positive = false;
  bool dont_care = false;  // matched a don't-care instance: excluded from precision
  double error_mm = -1.0;  // to the matched (or nearest) instance of the object (VSD: unitless); -1 if none
};

struct ImageMatch {
  std::vector<MatchedDetection> detections;
  int relevant_gt = 0;  // ground-truth instances of the object that count (not don't care)
};

// `error(detection, gt)` returns the pose error (mm, or the VSD); `diameter` of the object.
template <typename ErrorFn>
ImageMatch matchImage(std::vector<ResultRow> detections, const std::vector<GtForMatching>& gt, double diameter,
                      const MatchOptions& options, ErrorFn&& error) {
  ImageMatch out;
  std::stable_sort(detections.begin(), detections.end(), [](const ResultRow& a, const ResultRow& b) { return a.score > b.score; });
  std::vector<bool> used(gt.size(), false);
  for (const GtForMatching& g : gt) out.relevant_gt += g.visib_fract >= options.min_visib_fract;
  for (const ResultRow& d : detections) {
    MatchedDetection m;
    m.detection = d;
    int best = -1;
    double best_error = 1e300;
    for (size_t i = 0; i < gt.size(); ++i) {
      if (used[i]) continue;
      const double e = error(d, gt[i].instance);
      if (e < best_error) best_error = e, best = static_cast<int>(i);
    }
    if (best >= 0) m.error_mm = best_error;
    if (best >= 0 && best_error <= options.limit(diameter)) {
      used[best] = true;
      if (gt[best].visib_fract >= options.min_visib_fract) m.true_positive = true;
      else m.dont_care = true;
    }
    out.detections.push_back(m);
  }
  return out;
}

struct PrCurvePoint {
  double threshold, precision, recall;
};

struct PrSummary {
  std::vector<PrCurvePoint> curve;  // one point per distinct score, high to low
  double best_f1 = 0.0, best_threshold = 0.0, precision_at_best = 0.0, recall_at_best = 0.0;
};

// Precision-recall over the score threshold from all images' matches of one object.
PrSummary precisionRecall(const std::vector<ImageMatch>& images);

}  // namespace lchf::eval
