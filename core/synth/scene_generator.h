#pragma once
// Generates complete BOP datasets of table-top scenes: many instances of the chosen objects
// standing and lying on a table, distractor clutter, and a handheld-like camera trajectory
// around the scene. Deterministic for a seed.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rgbd_frame.h"
#include "synth/sensor_model.h"
#include "util/progress.h"

namespace lchf::synth {

enum class Container {
  kTable,  // household: objects spread on a table top
  kBin,    // bin picking: a walled bin, objects piled on each other
};

struct SceneGeneratorOptions {
  std::vector<int> object_ids = {1, 2};  // bundled ids; default: the bin-picking objects
  // The objects of a BOP models/ folder instead of the bundled ones (scanned meshes, a user's
  // own): object_ids then name that folder's objects, all of them when empty.
  std::filesystem::path models_dir;
  Container container = Container::kTable;
  // Objects lie at any rotation (a uniform random rotation, dropped onto the support) instead
  // of standing or lying on one of three sides.
  bool any_rotation = false;
  // Real RGB-D frames as backgrounds (synth/real_background.h): each generated frame is one of
  // these frames (in turn) with its own arrangement of the objects on its dominant plane,
  // composited by depth; the sensor model applies to the rendered pixels only, and the frame's
  // own intrinsics are used. No support mesh, no camera sweep: the camera is the real one, and
  // frames share no world frame (no cam_R_w2c is written). Empty: our own tables and bins.
  std::filesystem::path backgrounds_dataset;
  std::vector<std::pair<int, int>> background_frames;  // (scene, image); empty: all of them
  int scenes = 1;
  int frames_per_scene = 10;
  int instances_per_object = 3;
  int distractors = 4;           // clutter shapes among the objects
  int foreground_occluders = 1;  // tall shapes between the camera path and the scene
  uint64_t seed = 1;
  // A Kinect-like camera: 640 x 480, fx = fy = 575.
  Intrinsics intrinsics{575.0, 575.0, 319.5, 239.5, 640, 480};
  double camera_distance_mm = 800.0;  // mean distance from the scene centre
  double depth_scale = 0.1;           // stored depth units of 0.1 mm, as BOP's synthetic sets
  SensorOptions sensor;
  // A shard of the run (lchf synth --shard K/N): only the scenes whose id is K-1 modulo N. Every
  // scene has its own seed, so the N shards together generate the whole run's scenes byte for
  // byte; mergeGeneratedShards (synth/shard_merge.h) puts their folders into one dataset. A
  // sharded run also writes synth_shard.json, which the merge checks.
  int shard_index = 1, shard_count = 1;

  // Empty when valid; else names the field and the rule.
  std::string validate() const;
};

struct GenerationSummary {
  int scenes = 0;
  int frames = 0;
  int instances = 0;  // ground-truth instances over all frames
};

// Writes <out>/models, <out>/camera.json and <out>/test/<scene>/... Throws DataError on I/O
// failure, std::invalid_argument for bad options, Cancelled when `progress` asks to stop.
GenerationSummary generateDataset(const std::filesystem::path& out, const SceneGeneratorOptions& options,
                                  ProgressSink* progress = nullptr);

// Frames of scenes without any object of interest: the bin and the table with distractor
// clutter and foreground occluders, through the same sensor model and camera sweeps as the
// generated datasets. What the forest's background priors are learnt from (lchf/
// background_prior.h): generic surroundings, never the frames a forest is evaluated on.
struct BackgroundFrameOptions {
  int frames = 16;
  int distractors = 6;
  uint64_t seed = 7;
  Intrinsics intrinsics{575.0, 575.0, 319.5, 239.5, 640, 480};
};

using BackgroundFrame = RgbdFrame;

// Throws std::invalid_argument for frames outside 0..1000, Cancelled when `progress` asks to stop.
std::vector<BackgroundFrame> generateBackgroundFrames(const BackgroundFrameOptions& options,
                                                      ProgressSink* progress = nullptr);

}  // namespace lchf::synth
