#include "lchf/train_object.h"

#include <cmath>
#include <stdexcept>

#include "lchf/background_prior.h"
#include "lchf/train_option_table.h"
#include "lchf/training_data.h"
#include "synth/real_background.h"

namespace lchf::detector {

std::string TrainRequest::validate() const {
  if (obj_id <= 0) return "obj_id must be a positive object id";
  // The request's own rows; its parts' validate() check theirs, prefixed below.
  if (std::string e = validateByTable(trainRequestOwnOptionTable(), *this); !e.empty()) return e;
  PatchOptions p = patch;
  p.side_mm = 1.0;  // set from the model later; only the other fields are the user's
  for (const auto& [prefix, e] : {std::pair<const char*, std::string>{"training.", training.validate()},
                                  {"forest.", forest.validate()}, {"patch.", p.validate()}}) {
    if (!e.empty()) return prefix + e;
  }
  return {};
}

Forest trainObjectForest(const ObjectModel& model, const TrainRequest& request, ProgressSink* progress) {
  if (std::string e = request.validate(); !e.empty()) throw std::invalid_argument(e);
  PatchOptions patch = request.patch;
  patch.side_mm = request.patch_fraction * model.bboxSize().maxCoeff();
  const TrainingData data = buildTrainingData(model, request.training, patch, progress);
  Forest forest = trainForest(model, request.obj_id, data, request.forest, patch, request.patch_fraction, progress);
  forest.modalities = request.training.modalities;
  forest.training = request.training;
  synth::BackgroundFrameOptions background;
  background.frames = request.background_frames;
  background.intrinsics = request.training.camera;
  std::vector<synth::BackgroundFrame> frames = synth::generateBackgroundFrames(background, progress);
  if (!request.background_dataset.empty()) {
    for (synth::BackgroundFrame& f : synth::loadBackgroundFrames(request.background_dataset, request.background_images)) {
      frames.push_back(std::move(f));
    }
  }
  learnLeafPriors(&forest, data, frames, {}, progress);
  return forest;
}

FeatureSet parseFeatureSet(const std::string& name) {
  if (name == "rgbd") return FeatureSet::kRgbD;
  if (name == "rgb") return FeatureSet::kRgbOnly;
  if (name == "depth") return FeatureSet::kDepthOnly;
  throw std::invalid_argument("feature set must be rgbd, rgb or depth, not '" + name + "'");
}

std::string featureSetName(FeatureSet set) {
  switch (set) {
    case FeatureSet::kRgbOnly: return "rgb";
    case FeatureSet::kDepthOnly: return "depth";
    case FeatureSet::kRgbD: break;
  }
  return "rgbd";
}

}  // namespace lchf::detector
