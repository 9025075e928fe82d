#pragma once
// The training options of `lchf train`: one flag per row of lchf/train_option_table.h, plus
// what is not a number or a switch (--radius, --features). The dataset, the output and the
// background dataset are the command's own.
#include <CLI/CLI.hpp>

#include <string>

#include "lchf/train_object.h"

namespace lchf::cli {

// Binds the flags to `request`; --features to `feature_set` (rgbd, rgb or depth), which the
// command parses into request->patch.feature_set after the flags are read.
void addTrainFlags(CLI::App* cmd, detector::TrainRequest* request, std::string* feature_set);

}  // namespace lchf::cli
