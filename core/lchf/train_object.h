#pragma once
// One object's forest from its mesh: training views rendered, patches extracted, trees grown,
// parameters stored with the trees. The one path `lchf train` and the studio's Train dialog
// take, so both validate and train identically.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "lchf/forest.h"
#include "model/object_model.h"
#include "util/progress.h"

namespace lchf::detector {

struct TrainRequest {
  int obj_id = 0;
  // Patch side as a fraction of the object's largest bounding-box side (Eq. 5): the paper
  // studies 1/3, 1/2, 2/3, 4/5 and 1.
  double patch_fraction = 2.0 / 3.0;
  TrainingDataOptions training;
  ForestOptions forest;
  PatchOptions patch;  // side_mm is set from patch_fraction and the model
  // Beyond the paper: generic background frames (bins and tables with clutter, rendered
  // without the object) the leaves' background priors are learnt from (lchf/
  // background_prior.h). 0: none, every leaf starts at the paper's p_fg = 1.
  int background_frames = 16;
  // Beyond the paper: real RGB-D frames with none of the objects (a BOP dataset; `frames`
  // as (scene, image), all of its frames when empty) whose patches join the generated
  // background frames above. Real clutter looks nothing like our bins and tables. Empty: none.
  std::filesystem::path background_dataset;
  std::vector<std::pair<int, int>> background_images;

  // Empty when valid; else the first rule broken, naming the field (the core's own message,
  // shown by the CLI and by the studio's form before anything runs).
  std::string validate() const;
};

// Throws std::invalid_argument for a request that does not validate(), Cancelled when
// `progress` asks to stop (nothing is left behind: the caller saves only a returned forest).
Forest trainObjectForest(const ObjectModel& model, const TrainRequest& request, ProgressSink* progress = nullptr);

FeatureSet parseFeatureSet(const std::string& name);  // "rgbd", "rgb", "depth"; throws otherwise
std::string featureSetName(FeatureSet set);

}  // namespace lchf::detector
