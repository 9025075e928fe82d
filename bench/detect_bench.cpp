// Detector benchmark (issue targets, per 640x480 frame and object on this 2-core machine):
//   full: 10 trees, 2/3 patch, 10 iterations          <= 150 ms
//   fast: 2 trees, 1/2 patch, no iterations           <= 30 ms
//   training 10 trees from level-2 views of a bundled object  <= 120 s
// Prints medians over several frames and runs, the ratio of each figure to its target and to
// the paper's reported 2 s per frame, peak memory and the forest file size.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "bench_support.h"
#include "dataset/dataset.h"
#include "lchf/detector.h"
#include "lchf/detector_model.h"
#include "lchf/pose_search.h"
#include "lchf/forest_io.h"
#include "lchf/train_object.h"
#include "synth/bundled_objects.h"
#include "synth/scene_generator.h"

using namespace lchf;
using namespace lchf::detector;
using lchf::bench::median;

namespace {

double seconds(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Forest train(const ObjectModel& model, int trees, double fraction, double* train_seconds) {
  TrainRequest request;  // as lchf train does it
  request.obj_id = 1;
  request.patch_fraction = fraction;
  request.forest.trees = trees;
  const auto start = std::chrono::steady_clock::now();
  Forest forest = trainObjectForest(model, request);
  *train_seconds = seconds(start);
  return forest;
}

}  // namespace

int main() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lchf_detect_bench";
  std::filesystem::remove_all(dir);
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {1, 2};
  scene.instances_per_object = 3;
  scene.frames_per_scene = 5;
  scene.seed = 3;
  synth::generateDataset(dir, scene);
  const auto dataset = Dataset::open(dir);
  const ObjectModel cup = *dataset->model(1);

  double full_train = 0, fast_train = 0;
  const Forest full = train(cup, 10, 2.0 / 3.0, &full_train);
  const Forest fast = train(cup, 2, 0.5, &fast_train);
  saveForest(dir / "full.lchf", full);
  const double file_mb = std::filesystem::file_size(dir / "full.lchf") / 1e6;

  std::vector<Frame> frames;
  std::vector<Modalities> modalities;
  for (int im_id : dataset->scene(0)->imageIds()) frames.push_back(dataset->loadFrame(0, im_id));
  std::vector<double> feature_times;
  for (const Frame& f : frames) {
    const auto start = std::chrono::steady_clock::now();
    modalities.push_back(computeModalities(f.colour, f.depth_mm, f.camera.intrinsics, full.modalities));
    feature_times.push_back(seconds(start));
  }
  struct Timing {
    double total = 0.0;
    StageSeconds stages;  // medians of each stage
  };
  auto run = [&](const Forest& forest, int iterations, int verify, int in_plane_search = 1, int pose_search = 0) {
    DetectorOptions options;
    options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
    options.localisation.max_hypotheses = 10;
    options.latent.iterations = iterations;
    options.verification.verify_rotations = verify;
    options.descent.in_plane_search = in_plane_search;
    options.search.pose_search = pose_search;
    options.keep_trace = false;
    std::vector<double> times, descent, voting, localisation, verification, labelling, refinement;
    const auto shared_forest = std::shared_ptr<const Forest>(std::shared_ptr<const Forest>(), &forest);  // not owned
    const auto shared_cup = std::shared_ptr<const ObjectModel>(std::shared_ptr<const ObjectModel>(), &cup);
    const DetectorModel prepared = prepareDetectorModel(shared_forest, verify > 0 ? shared_cup : nullptr, options);
    for (int rep = 0; rep < 2; ++rep) {
      for (size_t i = 0; i < frames.size(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        const DetectionResult r = detect(prepared, modalities[i], frames[i].camera.intrinsics, options);
        times.push_back(seconds(start));
        descent.push_back(r.stages.descent), voting.push_back(r.stages.voting);
        localisation.push_back(r.stages.localisation), verification.push_back(r.stages.verification);
        labelling.push_back(r.stages.labelling), refinement.push_back(r.stages.refinement);
      }
    }
    Timing t;
    t.total = median(times);
    t.stages = {median(descent), median(voting), median(localisation), median(verification), median(labelling), median(refinement)};
    return t;
  };
  auto stages = [](const Timing& t) {
    std::printf("      stages (median ms): descent %.1f, voting %.1f, localisation %.1f, verification %.1f, labelling %.1f, segmentation %.1f\n",
                1e3 * t.stages.descent, 1e3 * t.stages.voting, 1e3 * t.stages.localisation, 1e3 * t.stages.verification,
                1e3 * t.stages.labelling, 1e3 * t.stages.refinement);
  };
  const double features = median(feature_times);
  // The pose search's table is loaded (or built, the first time) once per object and run, when
  // the object is prepared: timed apart, so it does not sit in the medians.
  const auto table_start = std::chrono::steady_clock::now();
  const auto table = loadOrBuildPoseSearchTable(cup);
  const double table_seconds = seconds(table_start);
  const Timing full_run = run(full, 10, 0), verified_run = run(full, 10, 5), fast_run = run(fast, 0, 0);
  const Timing pose_searched_run = run(full, 10, 5, 1, 4);
  const Timing searched_run = run(full, 10, 5, 8, 4);
  const double t_full = full_run.total, t_full_verified = verified_run.total, t_fast = fast_run.total;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("detect_bench: coffee cup, %zu generated 640x480 frames, median of %zu runs each\n", frames.size(), 2 * frames.size());
  std::printf("  modalities (once per image, shared by all objects): %.1f ms\n", 1e3 * features);
  std::printf("  full (10 trees, 2/3 patch, 10 iterations):       %7.1f ms + features  target 150 ms: %.2fx of target, paper 2 s: %.1fx faster\n",
              1e3 * t_full, (t_full + features) / 0.150, 2.0 / (t_full + features));
  stages(full_run);
  std::printf("  full + rotation verification (5 modes):          %7.1f ms + features\n", 1e3 * t_full_verified);
  stages(verified_run);
  std::printf("  full + verification + pose search (4 poses):     %7.1f ms + features  %.1fx the verified run\n",
              1e3 * pose_searched_run.total, pose_searched_run.total / verified_run.total);
  stages(pose_searched_run);
  std::printf("  ... + in-plane search (8 turns):                 %7.1f ms + features  %.1fx the verified run\n", 1e3 * searched_run.total,
              searched_run.total / verified_run.total);
  stages(searched_run);
  std::printf("  fast (2 trees, 1/2 patch, no iterations):        %7.1f ms + features  target 30 ms:  %.2fx of target, paper 1 s: %.1fx faster\n",
              1e3 * t_fast, (t_fast + features) / 0.030, 1.0 / (t_fast + features));
  stages(fast_run);
  std::printf("  training 10 trees, level-2 views (%ld patches):  %7.1f s   target 120 s: %.2fx of target\n",
              full.training_patches, full_train, full_train / 120.0);
  std::printf("  training 2 trees, 1/2 patch:                     %7.1f s\n", fast_train);
  std::printf("  pose search table (%zu views; built once per object, then read from the disk cache): %.2f s\n", table->views.size(), table_seconds);
  std::printf("  forest file: %.1f MB; peak memory: %.0f MB\n", file_mb, usage.ru_maxrss / 1024.0);
  std::filesystem::remove_all(dir);
  return 0;
}
