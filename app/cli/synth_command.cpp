// `lchf synth`: generate a synthetic multi-instance BOP dataset from the bundled objects.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "progress_bar.h"
#include "synth/bundled_objects.h"
#include "synth/real_background.h"
#include "synth/scene_generator.h"
#include "synth/shard_merge.h"
#include "dataset/frame_job.h"

namespace lchf::cli {
namespace {

struct SynthCommandOptions {
  std::string out;
  synth::SceneGeneratorOptions generator;
  std::string container = "table";
  std::string models_dir, backgrounds;
  std::vector<int> obj_ids;
  std::vector<std::string> background_images;
  bool no_depth_noise = false;
  bool no_quantisation = false;
  bool no_edge_dropout = false;
  bool no_grazing_dropout = false;
  bool no_holes = false;
  bool no_lighting_changes = false;
  std::string shard;               // K/N or slurm
  std::vector<std::string> merge;  // shards to put together into --out
};

// `lchf synth --merge PART... --out DIR`: the shards of a split run into one dataset.
int runMerge(const SynthCommandOptions& options) {
  std::vector<std::filesystem::path> parts(options.merge.begin(), options.merge.end());
  const synth::ShardMergeSummary summary = synth::mergeGeneratedShards(parts, options.out);
  std::printf("merged %d shard(s) into %s: %d scene(s), %d shared file(s)\n", summary.shards, options.out.c_str(),
              summary.scenes, summary.files);
  return 0;
}

int runSynth(SynthCommandOptions& options) {
  if (!options.merge.empty()) return runMerge(options);
  if (!options.shard.empty()) {
    FrameSelection shard;  // the frame jobs' --shard parser: K/N, or slurm from the job array
    if (const std::string e = parseShard(options.shard, &shard); !e.empty()) {
      std::fprintf(stderr, "error: %s\n", e.c_str());
      return 2;
    }
    options.generator.shard_index = shard.shard_index;
    options.generator.shard_count = shard.shard_count;
  }
  synth::SensorOptions& sensor = options.generator.sensor;
  sensor.depth_noise = !options.no_depth_noise;
  sensor.quantisation = !options.no_quantisation;
  sensor.edge_dropout = !options.no_edge_dropout;
  sensor.grazing_dropout = !options.no_grazing_dropout;
  sensor.random_holes = !options.no_holes;
  sensor.lighting_changes = !options.no_lighting_changes;
  options.generator.container = options.container == "bin" ? synth::Container::kBin : synth::Container::kTable;
  if (!options.models_dir.empty()) {
    options.generator.models_dir = options.models_dir;
    options.generator.object_ids = options.obj_ids;
  } else if (!options.obj_ids.empty()) {
    std::fprintf(stderr, "error: --obj-ids names objects of --models; the bundled objects are chosen by --objects\n");
    return 2;
  }
  options.generator.backgrounds_dataset = options.backgrounds;
  try {
    options.generator.background_frames = synth::parseFrameRefs(options.background_images);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: --background-images: %s\n", e.what());
    return 2;
  }
  if (const std::string error = options.generator.validate(); !error.empty()) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 2;
  }
  ProgressBar progress;
  try {
    const auto summary = synth::generateDataset(options.out, options.generator, &progress);
    std::printf("wrote %s: %d scene(s), %d frame(s), %d ground-truth instance(s)\n", options.out.c_str(),
                summary.scenes, summary.frames, summary.instances);
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled: the frames written so far are complete files, the scene JSON of the "
                         "interrupted scene is not written\n");
    return 130;
  }
  return 0;
}

}  // namespace

std::function<int()> addSynthCommand(CLI::App& app) {
  auto options = std::make_shared<SynthCommandOptions>();
  CLI::App* cmd = app.add_subcommand("synth", "Generate a synthetic multi-instance RGB-D dataset in the BOP format");
  cmd->add_option("--out", options->out, "output dataset folder")->required();
  std::string objects_help = "bundled object ids (default 1 2, the bin-picking objects):";
  for (const auto& o : synth::bundledObjects()) objects_help += " " + std::to_string(o.obj_id) + "=" + o.name;
  cmd->add_option("--objects", options->generator.object_ids, objects_help);
  cmd->add_option("--models", options->models_dir,
                  "a BOP models/ folder whose objects to place instead of the bundled ones (meshes in mm)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--obj-ids", options->obj_ids, "with --models: the objects to place (default: all of models_info.json)");
  cmd->add_flag("--any-rotation", options->generator.any_rotation,
                "objects lie at any rotation (default: standing or on one of three sides)");
  cmd->add_option("--backgrounds", options->backgrounds,
                  "a BOP dataset of real RGB-D frames: each frame is one of them with the objects on its dominant plane, "
                  "composited by depth, with the frame's intrinsics (no camera sweep, no support mesh)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--background-images", options->background_images,
                  "with --backgrounds: the frames to use, as SCENE:IMAGE (default: all of them)");
  cmd->add_option("--scenes", options->generator.scenes, "number of scenes")->capture_default_str();
  cmd->add_option("--frames", options->generator.frames_per_scene, "frames per scene")->capture_default_str();
  cmd->add_option("--instances", options->generator.instances_per_object, "instances of each object per scene")
      ->capture_default_str();
  cmd->add_option("--distractors", options->generator.distractors, "clutter shapes per scene")->capture_default_str();
  cmd->add_option("--seed", options->generator.seed, "random seed (same seed, same bytes)")->capture_default_str();
  cmd->add_option("--distance", options->generator.camera_distance_mm, "mean camera distance in mm")
      ->capture_default_str();
  cmd->add_option("--container", options->container, "table (household scenes) or bin (bin picking, piles)")
      ->check(CLI::IsMember({"table", "bin"}))
      ->capture_default_str();
  cmd->add_option("--occluders", options->generator.foreground_occluders, "foreground occluders per scene")
      ->capture_default_str();
  synth::SensorOptions& sensor = options->generator.sensor;
  cmd->add_flag("--no-depth-noise", options->no_depth_noise, "no axial depth noise (default: 1.4 mm at 1 m, ~z^2)");
  cmd->add_flag("--no-quantisation", options->no_quantisation, "no disparity quantisation (default: 1/8 px, 75 mm baseline)");
  cmd->add_flag("--no-edge-dropout", options->no_edge_dropout, "keep depth at depth discontinuities");
  cmd->add_flag("--no-grazing-dropout", options->no_grazing_dropout, "keep depth at grazing angles (default: dropped beyond 78 deg)");
  cmd->add_flag("--no-holes", options->no_holes, "no random small holes (default: 30 per frame)");
  cmd->add_flag("--no-lighting-changes", options->no_lighting_changes, "same light in every frame");
  cmd->add_option("--lateral-offset", sensor.lateral_offset_px, "depth shifted against colour, pixels")->capture_default_str();
  cmd->add_option("--colour-noise", sensor.colour_noise_sigma, "colour noise sigma (8-bit units)")->capture_default_str();
  cmd->add_option("--shard", options->shard,
                  "K/N: generate only the scenes K-1, K-1+N, ... of the run (each scene has its own seed: the N shards "
                  "are the whole run's scenes byte for byte), into --out; slurm: K and N from the Slurm job array");
  cmd->add_option("--merge", options->merge,
                  "put the shards of one --shard run (their --out folders, all N) together into --out, the dataset the "
                  "unsharded run writes")
      ->check(CLI::ExistingDirectory);
  return [cmd, options]() { return cmd->parsed() ? runSynth(*options) : -1; };
}

}  // namespace lchf::cli
