#pragma once
// Evaluates a BOP results list against a dataset's ground truth: per object the
// precision-recall curve over the score threshold, F1 at the best threshold, the
// accurate-detection rate of the top hypothesis per image (the paper's Tables 5-6), the mean
// error of true positives, and the runtime per image.
#include <map>
#include <optional>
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
// = aggregate(matchImages(...)).
EvaluationReport evaluate(const Dataset& dataset, const std::vector<ResultRow>& results, const MatchOptions& options,
                          bool all_gt_images = false);

// The first stage: one image's matches, per object. What a shard of a split evaluation writes
// (eval/match_parts.h) and the merge aggregates.
struct ImageMatches {
  int scene_id = 0, im_id = 0;
  std::optional<double> time_s;       // the results' time column; none without results here
  std::map<int, ImageMatch> objects;  // obj_id -> (every object of the results or the ground truth)
};

// The images evaluate() judges (those with ground truth, of the results or all of them), in
// (scene, image) order; of those, every `shard_count`-th from the `shard_index`-th (1-based).
// `*total` (optional): how many images the unsharded run judges.
std::vector<ImageMatches> matchImages(const Dataset& dataset, const std::vector<ResultRow>& results,
                                      const MatchOptions& options, bool all_gt_images, int shard_index = 1,
                                      int shard_count = 1, int* total = nullptr);

// The second stage: the report from every image's matches (in (scene, image) order).
EvaluationReport aggregate(const std::vector<ImageMatches>& images, const ModelsInfo& infos);

}  // namespace lchf::eval
