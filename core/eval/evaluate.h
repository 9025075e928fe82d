#pragma once
// Evaluates a BOP results list against a dataset's ground truth: per object the
// precision-recall curve over the score threshold, F1 at the best threshold, the
// accurate-detection rate of the top hypothesis per image (the paper's Tables 5-6), the mean
// error of true positives, and the runtime per image.
#include <map>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "eval/matching.h"

namespace lchf::eval {

struct ObjectReport {
  int obj_id = 0;
  bool symmetric = false;
  PrSummary pr;
  int images = 0;               // images in which the object has a relevant instance
  int top1_correct = 0;         // of those, images whose best detection is a true positive
  double mean_tp_error_mm = 0.0;
  int true_positives_at_best = 0;
  double top1Rate() const { return images > 0 ? static_cast<double>(top1_correct) / images : 0.0; }
};

struct EvaluationReport {
  std::map<int, ObjectReport> objects;
  double median_time_s = 0.0, p90_time_s = 0.0;
  int images = 0;
  double meanF1() const;
};

// Evaluates on the images that appear in `results` or, if `all_gt_images`, every image with
// ground truth in the dataset's split (then images without results count as misses).
EvaluationReport evaluate(const Dataset& dataset, const std::vector<ResultRow>& results, const MatchOptions& options,
                          bool all_gt_images = false);

}  // namespace lchf::eval
