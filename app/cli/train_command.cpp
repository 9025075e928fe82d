// `lchf train`: trains a Latent-Class Hough Forest for one object of a dataset, or for each of
// its objects (--all-objects, a share of them with --shard K/N: one task of a job array each).
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/bop_layout.h"
#include "dataset/dataset.h"
#include "dataset/frame_job.h"
#include "lchf/forest_io.h"
#include "lchf/train_object.h"
#include "progress_bar.h"
#include "synth/real_background.h"
#include "train_flags.h"

namespace lchf::cli {
namespace {

struct TrainOptions {
  std::string dataset, out, feature_set = "rgbd", background_dataset;
  std::vector<std::string> background_images;
  detector::TrainRequest request;
  bool all_objects = false;
  std::string shard;
};

int trainOne(TrainOptions& o, const Dataset& dataset);

// --all-objects: every object of the dataset (or the shard's share of them, in id order: the
// K-th, the K+N-th, ...) into <out>/obj_XXXXXX.lchf.
int runTrainAll(TrainOptions& o, const Dataset& dataset) {
  FrameSelection shard;  // the frame jobs' --shard parser: K/N, or slurm from the job array
  if (!o.shard.empty()) {
    if (const std::string e = parseShard(o.shard, &shard); !e.empty()) {
      std::fprintf(stderr, "error: %s\n", e.c_str());
      return 2;
    }
  }
  const std::vector<int> ids = dataset.objectIds();
  const std::filesystem::path dir = o.out;
  std::filesystem::create_directories(dir);
  int trained = 0;
  for (size_t i = static_cast<size_t>(shard.shard_index - 1); i < ids.size(); i += static_cast<size_t>(shard.shard_count)) {
    TrainOptions one = o;
    one.request.obj_id = ids[i];
    one.out = (dir / ("obj_" + bop::id6(ids[i]) + ".lchf")).string();
    std::printf("object %d (%zu of %zu)\n", ids[i], i + 1, ids.size());
    if (const int code = trainOne(one, dataset); code != 0) return code;
    ++trained;
  }
  std::printf("trained %d of the dataset's %zu object(s) into %s\n", trained, ids.size(), dir.c_str());
  return 0;
}

int runTrain(TrainOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  if (o.all_objects && o.request.obj_id != 0) {
    std::fprintf(stderr, "error: --obj-id names one object, --all-objects all of them: give one of the two\n");
    return 2;
  }
  if (o.all_objects) return runTrainAll(o, *dataset);
  if (!o.shard.empty()) {
    std::fprintf(stderr, "error: --shard splits the objects of --all-objects\n");
    return 2;
  }
  if (o.request.obj_id == 0) {
    std::fprintf(stderr, "error: --obj-id or --all-objects is required\n");
    return 2;
  }
  return trainOne(o, *dataset);
}

int trainOne(TrainOptions& o, const Dataset& d) {
  const Dataset* dataset = &d;
  if (!dataset->modelsInfo().count(o.request.obj_id)) {
    std::fprintf(stderr, "error: object %d is not in %s\n", o.request.obj_id, dataset->modelsDir().c_str());
    return 2;
  }
  if (dataset->datasetCamera()) o.request.training.camera = dataset->datasetCamera()->intrinsics;
  o.request.background_dataset = o.background_dataset;
  try {
    o.request.background_images = synth::parseFrameRefs(o.background_images);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: --background-images: %s\n", e.what());
    return 2;
  }
  o.request.patch.feature_set = detector::parseFeatureSet(o.feature_set);
  if (std::string e = o.request.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  const auto model = dataset->model(o.request.obj_id);
  ProgressBar progress;
  const auto start = std::chrono::steady_clock::now();
  try {
    const detector::Forest forest = detector::trainObjectForest(*model, o.request, &progress);
    detector::saveForest(o.out, forest);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    long leaves = 0;
    for (const auto& t : forest.trees) leaves += static_cast<long>(t.leaves.size());
    std::printf("\ntrained %zu trees (%ld leaves), %ld patches in %.1f s; wrote %s\n", forest.trees.size(), leaves,
                forest.training_patches, seconds, o.out.c_str());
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
  cmd->add_option("--obj-id", o->request.obj_id, "object id");
  cmd->add_flag("--all-objects", o->all_objects,
                "a forest for every object of the dataset's models/, into the folder --out (obj_XXXXXX.lchf)");
  cmd->add_option("--shard", o->shard,
                  "with --all-objects, K/N: only the objects K, K+N, ... in id order (the N shards train each object "
                  "once); slurm: K and N from the Slurm job array");
  cmd->add_option("--out", o->out, "forest file to write (.lchf); with --all-objects, the folder")->required();
  cmd->add_option("--background-dataset", o->background_dataset,
                  "a BOP dataset of real RGB-D frames without the object whose patches the background priors also learn from")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--background-images", o->background_images,
                  "with --background-dataset: its frames to use, as SCENE:IMAGE (default: all; never the frames you evaluate on)");
  addTrainFlags(cmd, &o->request, &o->feature_set);
  return [cmd, o]() { return cmd->parsed() ? runTrain(*o) : -1; };
}

}  // namespace lchf::cli
