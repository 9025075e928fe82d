// `lchf info DATASET_DIR`: what a BOP dataset holds and what is wrong with it.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "progress_bar.h"
#include "util/error.h"

namespace lchf::cli {
namespace {

struct InfoOptions {
  std::string dataset_dir;
  std::string split;
  bool quick = false;  // do not decode the images
};

int runInfo(const InfoOptions& options) {
  const std::shared_ptr<Dataset> dataset = Dataset::open(options.dataset_dir, options.split);
  std::printf("dataset: %s\n", dataset->root().c_str());
  std::printf("models:  %s\n", dataset->modelsDir().c_str());
  std::printf("objects: %zu\n", dataset->modelsInfo().size());
  for (const auto& [obj_id, info] : dataset->modelsInfo()) {
    std::printf("  obj %-4d diameter %8.2f mm  size %.1f x %.1f x %.1f mm%s\n", obj_id, info.diameter,
                info.size.x(), info.size.y(), info.size.z(),
                !info.symmetries_continuous.empty() ? "  symmetric (continuous)"
                : !info.symmetries_discrete.empty()
                    ? ("  symmetric (" + std::to_string(info.symmetries_discrete.size()) + " discrete)").c_str()
                    : "");
  }
  if (const auto& camera = dataset->datasetCamera()) {
    const Intrinsics& k = camera->intrinsics;
    std::printf("camera.json: %dx%d fx %.3f fy %.3f cx %.3f cy %.3f depth_scale %g\n", k.width, k.height,
                k.fx, k.fy, k.cx, k.cy, camera->depth_scale);
  }
  std::string splits;
  for (const std::string& s : dataset->splits()) splits += (splits.empty() ? "" : ", ") + s;
  std::printf("splits: %s (showing '%s')\n", splits.empty() ? "none" : splits.c_str(), dataset->split().c_str());
  std::printf("scenes: %zu\n", dataset->sceneIds().size());
  long total_frames = 0, total_instances = 0;
  for (int scene_id : dataset->sceneIds()) {
    std::shared_ptr<const Scene> scene;
    try {
      scene = dataset->scene(scene_id);
    } catch (const DataError&) {
      std::printf("  scene %06d: cannot be read (see problems)\n", scene_id);
      continue;
    }
    long instances = 0;
    for (const auto& [im_id, list] : scene->gt) instances += static_cast<long>(list.size());
    total_frames += static_cast<long>(scene->cameras.size());
    total_instances += instances;
    if (scene->cameras.empty()) {
      std::printf("  scene %06d: no images (its scene_camera.json lists none)\n", scene_id);
      continue;
    }
    const SceneCamera& first = scene->cameras.begin()->second;
    std::printf("  scene %06d: %zu frames, %ld gt instances, fx %.3f fy %.3f cx %.3f cy %.3f%s\n",
                scene_id, scene->cameras.size(), instances, first.intrinsics.fx, first.intrinsics.fy,
                first.intrinsics.cx, first.intrinsics.cy,
                first.cam_from_world ? ", camera poses (cam_R_w2c)" : "");
  }
  std::printf("frames: %ld, gt instances: %ld\n", total_frames, total_instances);
  std::vector<std::string> problems = dataset->validate();
  if (!options.quick) {
    ProgressBar progress;
    try {
      const std::vector<std::string> images = dataset->validateImages(&progress);
      problems.insert(problems.end(), images.begin(), images.end());
    } catch (const Cancelled&) {
      problems.push_back("the images were not all decoded (cancelled)");
    }
  }
  if (problems.empty()) {
    std::printf("problems: none\n");
    return 0;
  }
  std::printf("problems: %zu\n", problems.size());
  for (const std::string& p : problems) std::printf("  - %s\n", p.c_str());
  return 3;
}

}  // namespace

std::function<int()> addInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print a BOP dataset's objects, scenes, frame counts, "
                                              "intrinsics and any problems found in it");
  cmd->add_option("dataset", options->dataset_dir, "BOP dataset folder (holds models/ and test/ ...)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--split", options->split, "split folder to show (default: test, or the first found)");
  cmd->add_flag("--quick", options->quick,
                "do not decode the images (by default every colour and depth image is read: truncated files, 8-bit or "
                "colour depth, sizes that disagree)");
  return [cmd, options]() { return cmd->parsed() ? runInfo(*options) : -1; };
}

}  // namespace lchf::cli
