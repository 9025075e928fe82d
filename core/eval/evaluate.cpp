#include "eval/evaluate.h"

#include <algorithm>
#include <optional>
#include <set>
#include <stdexcept>

#include "eval/pose_error.h"
#include "eval/vsd.h"

namespace lchf::eval {

double EvaluationReport::meanF1() const {
  if (objects.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [id, r] : objects) sum += r.pr.best_f1;
  return sum / static_cast<double>(objects.size());
}

std::vector<ImageMatches> matchImages(const Dataset& dataset, const std::vector<ResultRow>& results,
                                      const MatchOptions& options, bool all_gt_images, int shard_index, int shard_count,
                                      int* total) {
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) throw std::invalid_argument("shard: K/N needs 1 <= K <= N");
  std::map<std::pair<int, int>, std::vector<ResultRow>> by_image;
  std::set<int> result_objects;
  for (const ResultRow& r : results) {
    by_image[{r.scene_id, r.im_id}].push_back(r);
    result_objects.insert(r.obj_id);
  }
  if (all_gt_images) {
    for (int scene_id : dataset.sceneIds())
      for (int im_id : dataset.scene(scene_id)->imageIds()) by_image[{scene_id, im_id}];
  }
  std::map<int, std::vector<Eigen::Vector3f>> points;
  std::vector<ImageMatches> out;
  int judged = 0;  // images with ground truth so far: the shard split runs over these
  for (auto& [key, rows] : by_image) {
    const auto scene = dataset.scene(key.first);
    const auto gt_it = scene->gt.find(key.second);
    if (gt_it == scene->gt.end()) continue;
    if (judged++ % shard_count != shard_index - 1) continue;
    ImageMatches image;
    image.scene_id = key.first, image.im_id = key.second;
    if (!rows.empty()) image.time_s = rows.front().time_s;
    const auto info_it = scene->gt_info.find(key.second);
    // VSD judges against the measured depth: the frame is loaded once per image.
    std::optional<Frame> frame;
    if (options.metric == PoseMetric::kVsd) {
      frame = dataset.loadFrame(key.first, key.second);
      if (!frame->hasDepth()) throw std::runtime_error("VSD needs depth: scene " + std::to_string(key.first) + " image " + std::to_string(key.second) + " has none");
    }
    std::set<int> objects = result_objects;
    for (const GtInstance& g : gt_it->second) objects.insert(g.obj_id);
    for (int obj_id : objects) {
      if (!dataset.modelsInfo().count(obj_id)) continue;
      const ModelInfo& info = dataset.modelsInfo().at(obj_id);
      if (!points.count(obj_id)) points[obj_id] = evaluationPoints(*dataset.model(obj_id));
      std::vector<GtForMatching> gt;
      for (size_t i = 0; i < gt_it->second.size(); ++i) {
        if (gt_it->second[i].obj_id != obj_id) continue;
        const double visib = info_it != scene->gt_info.end() && i < info_it->second.size() ? info_it->second[i].visib_fract : 1.0;
        gt.push_back({gt_it->second[i], visib});
      }
      std::vector<ResultRow> dets;
      for (const ResultRow& r : rows)
        if (r.obj_id == obj_id) dets.push_back(r);
      const bool symmetric = info.isSymmetric();
      const auto& pts = points[obj_id];
      const auto model = options.metric == PoseMetric::kVsd ? dataset.model(obj_id) : nullptr;
      image.objects[obj_id] = matchImage(dets, gt, info.diameter, options, [&](const ResultRow& d, const GtInstance& g) {
        if (model) return vsdError(*model, d.cam_from_model, g.cam_from_model, frame->depth_mm, frame->camera.intrinsics, options.vsd);
        return poseError(pts, symmetric, d.cam_from_model, g.cam_from_model);
      });
    }
    out.push_back(std::move(image));
  }
  if (total != nullptr) *total = judged;
  return out;
}

EvaluationReport aggregate(const std::vector<ImageMatches>& images, const ModelsInfo& infos) {
  EvaluationReport report;
  std::map<int, std::vector<ImageMatch>> matches;
  std::vector<double> times;
  for (const ImageMatches& image : images) {
    ++report.images;
    if (image.time_s) times.push_back(*image.time_s);
    for (const auto& [obj_id, m] : image.objects) {
      ObjectReport& obj = report.objects[obj_id];
      obj.obj_id = obj_id;
      obj.symmetric = infos.contains(obj_id) && infos.at(obj_id).isSymmetric();
      if (m.relevant_gt > 0) {
        ++obj.images;
        if (!m.detections.empty() && m.detections.front().true_positive) ++obj.top1_correct;
      }
      matches[obj_id].push_back(m);
    }
  }
  for (auto& [obj_id, obj] : report.objects) {
    obj.pr = precisionRecall(matches[obj_id]);
    double sum = 0.0;
    int n = 0;
    for (const ImageMatch& m : matches[obj_id]) {
      for (const MatchedDetection& d : m.detections) {
        if (d.true_positive && d.detection.score >= obj.pr.best_threshold) sum += d.error_mm, ++n;
      }
    }
    obj.true_positives_at_best = n;
    obj.mean_tp_error_mm = n > 0 ? sum / n : 0.0;
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    report.median_time_s = times[times.size() / 2];
    report.p90_time_s = times[std::min(times.size() - 1, static_cast<size_t>(0.9 * times.size()))];
  }
  return report;
}

EvaluationReport evaluate(const Dataset& dataset, const std::vector<ResultRow>& results, const MatchOptions& options,
                          bool all_gt_images) {
  return aggregate(matchImages(dataset, results, options, all_gt_images), dataset.modelsInfo());
}

}  // namespace lchf::eval
