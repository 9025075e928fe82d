#pragma once
// Every training option a user sets, declared once as data (util/option_table.h), as the
// detector's are: each options struct's own rows make its validate(); the training request's
// table lifts them all into one (members "forest.trees", "training.viewpoints.level", ...), from
// which `lchf train`'s flags and the studio's Train Forest form are made. Not in the tables:
// what is not a number or a switch (the feature set, the view radii, the background dataset
// and its frames, the camera), which the CLI and the form handle themselves.
#include <string>
#include <vector>

#include "lchf/forest.h"
#include "lchf/train_object.h"
#include "lchf/training_data.h"
#include "util/option_table.h"

namespace lchf::detector {

const std::vector<OptionSpec<ForestOptions>>& forestOptionTable();
const std::vector<OptionSpec<TrainingDataOptions>>& trainingDataOptionTable();  // without its viewpoints'
const std::vector<OptionSpec<PatchOptions>>& patchOptionTable();  // side_mm comes from patch_fraction
const std::vector<OptionSpec<TrainRequest>>& trainRequestOwnOptionTable();  // patch_fraction, background_frames
// TrainRequest's own rows and every part's, lifted.
const std::vector<OptionSpec<TrainRequest>>& trainOptionTable();

// The option's help with its limits and default, e.g. "Number of trees (1 to 64; default 10)".
std::string describeTrainOption(const OptionSpec<TrainRequest>& spec);

}  // namespace lchf::detector
