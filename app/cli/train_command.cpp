// `lchf train`: trains a Latent-Class Hough Forest for one object of a dataset.
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "lchf/forest_io.h"
#include "progress_bar.h"

namespace lchf::cli {
namespace {

struct TrainOptions {
  std::string dataset, out, feature_set = "rgbd";
  int obj_id = 0;
  double patch_fraction = 2.0 / 3.0;
  detector::TrainingDataOptions training;
  detector::ForestOptions forest;
  detector::PatchOptions patch;
};

int runTrain(TrainOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  if (!dataset->modelsInfo().count(o.obj_id)) {
    std::fprintf(stderr, "error: object %d is not in %s\n", o.obj_id, dataset->modelsDir().c_str());
    return 2;
  }
  if (dataset->datasetCamera()) o.training.camera = dataset->datasetCamera()->intrinsics;
  const auto model = dataset->model(o.obj_id);
  o.patch.side_mm = o.patch_fraction * model->bboxSize().maxCoeff();
  o.patch.feature_set = o.feature_set == "rgb" ? detector::FeatureSet::kRgbOnly
                        : o.feature_set == "depth" ? detector::FeatureSet::kDepthOnly
                                                   : detector::FeatureSet::kRgbD;
  for (const std::string& e : {o.training.validate(), o.forest.validate(), o.patch.validate()}) {
    if (!e.empty()) {
      std::fprintf(stderr, "error: %s\n", e.c_str());
      return 2;
    }
  }
  ProgressBar progress;
  const auto start = std::chrono::steady_clock::now();
  try {
    const auto data = detector::buildTrainingData(*model, o.training, o.patch, &progress);
    detector::Forest forest = detector::trainForest(*model, o.obj_id, data, o.forest, o.patch, o.patch_fraction, &progress);
    forest.modalities = o.training.modalities;
    forest.training = o.training;
    detector::saveForest(o.out, forest);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    long leaves = 0;
    for (const auto& t : forest.trees) leaves += static_cast<long>(t.leaves.size());
    std::printf("\ntrained %zu trees (%ld leaves) on %zu views, %ld patches in %.1f s; wrote %s\n", forest.trees.size(),
                leaves, data.views.size(), forest.training_patches, seconds, o.out.c_str());
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled: no forest file written\n");
    return 130;
  }
  return 0;
}

}  // namespace

std::function<int()> addTrainCommand(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train a Latent-Class Hough Forest for one object of a dataset");
  cmd->add_option("--dataset", o->dataset, "BOP dataset whose models/ holds the object")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--obj-id", o->obj_id, "object id")->required();
  cmd->add_option("--out", o->out, "forest file to write (.lchf)")->required();
  cmd->add_option("--trees", o->forest.trees, "number of trees")->capture_default_str();
  cmd->add_option("--patch-fraction", o->patch_fraction, "patch side as a fraction of the object's largest bounding-box side (1/3, 1/2, 2/3, 4/5, 1)")->capture_default_str();
  cmd->add_option("--level", o->training.viewpoints.level, "icosahedron subdivision level of the training views (0-4)")->capture_default_str();
  cmd->add_option("--radius", o->training.viewpoints.radii_mm, "training view distance(s) in mm")->capture_default_str();
  cmd->add_option("--in-plane", o->training.viewpoints.in_plane_rotations, "in-plane rotations per viewpoint (camera roll)")->capture_default_str();
  cmd->add_flag("--upper-hemisphere", o->training.viewpoints.upper_hemisphere_only, "train on views from above only");
  cmd->add_option("--depth", o->forest.max_depth, "maximum tree depth")->capture_default_str();
  cmd->add_option("--min-samples", o->forest.min_samples, "minimum patches to split a node")->capture_default_str();
  cmd->add_option("--candidates", o->forest.candidate_templates, "candidate templates per node")->capture_default_str();
  cmd->add_option("--stride", o->training.patch_stride_px, "training patch stride in pixels")->capture_default_str();
  cmd->add_option("--features", o->feature_set, "rgbd, rgb (gradients only) or depth (normals only)")
      ->check(CLI::IsMember({"rgbd", "rgb", "depth"}))->capture_default_str();
  cmd->add_option("--seed", o->forest.seed, "random seed")->capture_default_str();
  cmd->add_option("--threads", o->forest.threads, "threads (0: all cores)")->capture_default_str();
  return [cmd, o]() { return cmd->parsed() ? runTrain(*o) : -1; };
}

}  // namespace lchf::cli
