// `lchf synth`: generate a synthetic multi-instance BOP dataset from the bundled objects.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "progress_bar.h"
#include "synth/bundled_objects.h"
#include "synth/scene_generator.h"

namespace lchf::cli {
namespace {

struct SynthCommandOptions {
  std::string out;
  synth::SceneGeneratorOptions generator;
  bool no_depth_noise = false;
  bool no_quantisation = false;
};

int runSynth(SynthCommandOptions& options) {
  options.generator.sensor.depth_noise = !options.no_depth_noise;
  options.generator.sensor.depth_quantisation = !options.no_quantisation;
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
  cmd->add_option("--scenes", options->generator.scenes, "number of scenes")->capture_default_str();
  cmd->add_option("--frames", options->generator.frames_per_scene, "frames per scene")->capture_default_str();
  cmd->add_option("--instances", options->generator.instances_per_object, "instances of each object per scene")
      ->capture_default_str();
  cmd->add_option("--distractors", options->generator.distractors, "clutter shapes per scene")->capture_default_str();
  cmd->add_option("--seed", options->generator.seed, "random seed (same seed, same bytes)")->capture_default_str();
  cmd->add_option("--distance", options->generator.camera_distance_mm, "mean camera distance in mm")
      ->capture_default_str();
  cmd->add_flag("--no-depth-noise", options->no_depth_noise, "turn off the depth noise");
  cmd->add_flag("--no-quantisation", options->no_quantisation, "keep sub-millimetre depth");
  return [cmd, options]() { return cmd->parsed() ? runSynth(*options) : -1; };
}

}  // namespace lchf::cli
