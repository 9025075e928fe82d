// tracking_bench: automatic camera tracking (annotation/camera_tracking.h) on generated handheld
// sequences through the sensor model, against the generator's truth: per sequence the worst and
// median camera error, the frames tracked and the time; with the stages switched off one by one
// (the chained odometry alone, without the depth refinement) as the baseline of the same run.
//   tracking_bench [--seeds 7,8,11] [--frames 20] [--drop N] [--unit-mm U] [--reference first|middle]
//                  [--objects 1,2,3,4,5]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "annotation/camera_tracking.h"
#include "dataset/dataset.h"
#include "synth/scene_generator.h"

using namespace lchf;

namespace {

struct Figures {
  double worst_mm = 0, median_mm = 0, worst_deg = 0;
  int tracked = 0, frames = 0;
  double seconds = 0;
};

Figures measure(const std::vector<annotation::TrackingFrame>& frames, const std::vector<Rigid3d>& truth, size_t reference,
                const annotation::TrackingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const annotation::TrackingResult r = annotation::trackCameras(frames, frames[reference].im_id, {}, options);
  Figures f;
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  f.frames = static_cast<int>(frames.size());
  std::vector<double> mm;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto it = r.world_from_cam.find(frames[i].im_id);
    if (it == r.world_from_cam.end()) continue;
    const Rigid3d diff = (truth[reference] * truth[i].inverse()).inverse() * it->second;
    mm.push_back(diff.translation.norm());
    f.worst_deg = std::max(f.worst_deg, Eigen::AngleAxisd(diff.rotation).angle() * 180.0 / M_PI);
  }
  f.tracked = static_cast<int>(mm.size());
  std::sort(mm.begin(), mm.end());
  if (!mm.empty()) f.worst_mm = mm.back(), f.median_mm = mm[mm.size() / 2];
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<uint64_t> seeds{7, 8, 11};
  int frames_per_scene = 20, drop = 0;
  double unit_mm = 0.1;
  bool middle = true;
  std::vector<int> objects{1, 2, 3, 4, 5};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--seeds") {
      seeds.clear();
      std::stringstream list(value);
      for (std::string s; std::getline(list, s, ',');) seeds.push_back(std::stoull(s));
    } else if (flag == "--frames") frames_per_scene = std::stoi(value);
    else if (flag == "--drop") drop = std::stoi(value);
    else if (flag == "--unit-mm") unit_mm = std::stod(value);
    else if (flag == "--reference") middle = value == "middle";
    else if (flag == "--objects") {
      objects.clear();
      std::stringstream list(value);
      for (std::string s; std::getline(list, s, ',');) objects.push_back(std::stoi(s));
    }
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  std::printf("tracking_bench: %d-frame generated sequences%s, depth stored in %.2f mm units, reference %s frame\n",
              frames_per_scene, drop ? (", every " + std::to_string(drop) + "th frame dropped").c_str() : "", unit_mm,
              middle ? "the middle" : "the first");
  std::printf("%-5s %-28s %8s %8s %9s %8s %8s\n", "seed", "configuration", "worst mm", "median", "worst deg", "tracked", "seconds");
  for (uint64_t seed : seeds) {
    std::string dir = "/tmp/tracking_bench_" + std::to_string(seed) + "_" + std::to_string(frames_per_scene) + "_objects";
    for (int id : objects) dir += "_" + std::to_string(id);
    synth::SceneGeneratorOptions options;
    options.object_ids = objects;
    options.instances_per_object = 1;
    options.frames_per_scene = frames_per_scene;
    options.seed = seed;
    if (!std::filesystem::exists(dir + "/models/models_info.json")) synth::generateDataset(dir, options);
    const auto dataset = Dataset::open(dir);
    std::vector<annotation::TrackingFrame> frames;
    std::vector<Rigid3d> truth;
    for (int im_id : dataset->scene(0)->imageIds()) {
      if (drop > 0 && im_id % drop == drop - 1) continue;
      const Frame f = dataset->loadFrame(0, im_id);
      cv::Mat units, mm;
      f.depth_mm.convertTo(units, CV_16U, 1.0 / unit_mm);  // as a sensor storing these units would
      units.convertTo(mm, CV_32F, unit_mm);
      frames.push_back({im_id, f.colour, mm, f.camera.intrinsics});
      truth.push_back(*f.camera.cam_from_world);
    }
    const size_t reference = middle ? frames.size() / 2 : 0;
    annotation::TrackingOptions chained, graph, full;
    chained.pose_graph = false, chained.refine = false;
    graph.refine = false;
    const std::pair<const char*, annotation::TrackingOptions> configs[] = {
        {"chained odometry", chained}, {"+ loop edges, pose graph", graph}, {"+ depth refinement (default)", full}};
    for (const auto& [name, o] : configs) {
      const Figures f = measure(frames, truth, reference, o);
      std::printf("%-5llu %-28s %8.2f %8.2f %9.3f %5d/%-2d %8.1f\n", static_cast<unsigned long long>(seed), name, f.worst_mm,
                  f.median_mm, f.worst_deg, f.tracked, f.frames, f.seconds);
    }
  }
  return 0;
}
