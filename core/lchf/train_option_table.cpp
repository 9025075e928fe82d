#include "lchf/train_option_table.h"

#include "render/viewpoint_option_table.h"

// Each row names only the fields it sets (see lchf/detector_option_table.cpp for why).
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace lchf::detector {

// Limits: what training handles, not what is sensible (docs/detector.md says that). Order: the
// order of the studio's form and of the CLI's help.
const std::vector<OptionSpec<ForestOptions>>& forestOptionTable() {
  using O = ForestOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "trees", .flag = "trees", .label = "Trees", .help = "Number of trees (the paper uses 10)",
       .field = &O::trees, .low = 1, .high = 64},
      {.member = "max_depth", .flag = "depth", .label = "Max depth", .help = "Maximum tree depth",
       .field = &O::max_depth, .low = 1, .high = 30},
      {.member = "min_samples", .flag = "min-samples", .label = "Min samples",
       .help = "A node with fewer training patches becomes a leaf", .field = &O::min_samples, .low = 1,
       .high = 1000000},
      {.member = "candidate_templates", .flag = "candidates", .label = "Candidate templates",
       .help = "Random templates tried per node", .field = &O::candidate_templates, .low = 1, .high = 1000},
      {.member = "seed", .flag = "seed", .label = "Seed",
       .help = "Random seed: training is deterministic for a seed", .field = &O::seed, .low = 0,
       .high = 2147483647},
      {.member = "thresholds_per_template", .flag = "thresholds", .label = "Thresholds per template",
       .help = "Split thresholds tried per candidate template, from the observed range of similarities",
       .field = &O::thresholds_per_template, .low = 1, .high = 100, .advanced = true},
      {.member = "tree_subset_fraction", .flag = "tree-subset", .label = "Patches per tree",
       .help = "Each tree trains on this random fraction of the training patches",
       .field = &O::tree_subset_fraction, .low = 0, .high = 1, .low_open = true, .step = 0.05, .decimals = 2,
       .advanced = true},
      {.member = "mean_shift_bandwidth_mm", .flag = "leaf-bandwidth", .label = "Leaf bandwidth (mm)",
       .help = "Mean-shift bandwidth of the leaves' vote modes", .field = &O::mean_shift_bandwidth_mm, .low = 0,
       .high = 1000, .low_open = true, .step = 1, .decimals = 1, .advanced = true},
      {.member = "max_modes_per_leaf", .flag = "leaf-modes", .label = "Modes per leaf",
       .help = "Vote modes kept per leaf", .field = &O::max_modes_per_leaf, .low = 1, .high = 16, .advanced = true},
      {.member = "threads", .flag = "threads", .label = "Threads", .help = "Training threads (0: all cores)",
       .field = &O::threads, .low = 0, .high = 1024, .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<TrainingDataOptions>>& trainingDataOptionTable() {
  using O = TrainingDataOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "patch_stride_px", .flag = "stride", .label = "Patch stride (px)",
       .help = "Training patch centres every n pixels on the object", .field = &O::patch_stride_px, .low = 1,
       .high = 64},
      {.member = "simulate_sensor", .flag = "sensor-noise", .label = "Simulate the depth sensor",
       .help = "Pass the training renders through the depth-sensor model (noise, quantisation, dropout at edges), "
               "so the depth features learn from depth as a sensor gives it",
       .field = &O::simulate_sensor},
      {.member = "sensor_seed", .flag = "sensor-seed", .label = "Sensor seed",
       .help = "Random seed of the simulated sensor", .field = &O::sensor_seed, .low = 0, .high = 2147483647,
       .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<PatchOptions>>& patchOptionTable() {
  using O = PatchOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "gradient_features", .flag = "gradient-features", .label = "Gradient features",
       .help = "Gradient features per patch, on the object's contour (Eq. 5)", .field = &O::gradient_features,
       .low = 0, .high = 63, .advanced = true},
      {.member = "normal_features", .flag = "normal-features", .label = "Normal features",
       .help = "Normal features per patch, on the object's body (Eq. 5)", .field = &O::normal_features, .low = 0,
       .high = 63, .advanced = true},
      {.member = "z_check_mm", .flag = "z-check", .label = "z-check (mm)",
       .help = "Tolerance of the z-check (Eq. 4; 0: off)", .field = &O::z_check_mm, .low = 0, .high = 10000,
       .step = 5, .decimals = 1, .advanced = true},
  };
  return table;
}

namespace {
ForestOptions& forestOf(TrainRequest& r) { return r.forest; }
TrainingDataOptions& trainingOf(TrainRequest& r) { return r.training; }
ViewpointOptions& viewpointsOf(TrainRequest& r) { return r.training.viewpoints; }
PatchOptions& patchOf(TrainRequest& r) { return r.patch; }
}  // namespace

const std::vector<OptionSpec<TrainRequest>>& trainRequestOwnOptionTable() {
  using O = TrainRequest;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "patch_fraction", .flag = "patch-fraction", .label = "Patch fraction",
       .help = "Patch side as a fraction of the object's largest bounding-box side (Eq. 5; the paper studies 1/3, "
               "1/2, 2/3, 4/5 and 1)",
       .field = &O::patch_fraction, .low = 0, .high = 1, .low_open = true, .step = 1.0 / 30.0, .decimals = 3},
      {.member = "background_frames", .flag = "background-frames", .label = "Background frames",
       .help = "Generic background frames (bins and tables with clutter, no object) the leaves' background and "
               "colour priors are learnt from (0: none, the paper's p_fg = 1)",
       .field = &O::background_frames, .low = 0, .high = 1000},
  };
  return table;
}

const std::vector<OptionSpec<TrainRequest>>& trainOptionTable() {
  static const std::vector<OptionSpec<TrainRequest>> table = [] {
    std::vector<OptionSpec<TrainRequest>> t = trainRequestOwnOptionTable();
    liftOptions(forestOptionTable(), "forest.", &forestOf, &t);
    liftOptions(viewpointOptionTable(), "training.viewpoints.", &viewpointsOf, &t);
    liftOptions(trainingDataOptionTable(), "training.", &trainingOf, &t);
    liftOptions(patchOptionTable(), "patch.", &patchOf, &t);
    return t;
  }();
  return table;
}

std::string describeTrainOption(const OptionSpec<TrainRequest>& spec) {
  std::string text = spec.help + " (";
  if (const std::string limits = spec.limits(); !limits.empty()) text += limits + "; ";
  return text + "default " + spec.format(spec.get(TrainRequest{})) + ")";
}

}  // namespace lchf::detector
