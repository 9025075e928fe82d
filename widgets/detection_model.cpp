#include "detection_model.h"

#include <algorithm>

namespace lchf::widgets {

void DetectionModel::setForest(std::shared_ptr<const detector::Forest> forest, const QString& path) {
  std::erase_if(forests_, [&](const LoadedForest& f) { return f.forest->obj_id == forest->obj_id; });
  forests_.push_back({std::move(forest), path});
  clear();
  emit forestsChanged();
}

void DetectionModel::removeForest(int index) {
  if (index < 0 || index >= static_cast<int>(forests_.size())) return;
  forests_.erase(forests_.begin() + index);
  clear();
  emit forestsChanged();
}

std::vector<std::shared_ptr<const detector::Forest>> DetectionModel::votingForests() const {
  std::vector<std::shared_ptr<const detector::Forest>> out;
  for (const LoadedForest& f : forests_) out.push_back(f.forest);
  return out;
}

void DetectionModel::clear() {
  detections_.clear();
  prepared_.reset();
  ++generation_;
}

std::shared_ptr<const detector::FrameDetection> DetectionModel::detection(int scene_id, int im_id) const {
  const auto it = detections_.find({scene_id, im_id});
  return it == detections_.end() ? nullptr : it->second;
}

bool DetectionModel::store(int generation, int scene_id, int im_id, std::shared_ptr<const detector::FrameDetection> detection) {
  if (generation != generation_) return false;  // the forests, the options or the data changed meanwhile
  detections_[{scene_id, im_id}] = std::move(detection);
  emit detectionStored(scene_id, im_id);
  return true;
}

DetectionModel::Prepared DetectionModel::prepared() const {
  return prepared_generation_ == generation_ ? prepared_ : nullptr;
}

void DetectionModel::keepPrepared(Prepared objects, int generation) {
  if (generation != generation_) return;
  prepared_ = std::move(objects);
  prepared_generation_ = generation;
}

}  // namespace lchf::widgets
