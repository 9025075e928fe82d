#include "synth/scene_generator.h"

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "dataset/images.h"
#include "render/rasterizer.h"
#include "render/viewpoints.h"
#include "render/visibility.h"
#include "synth/bundled_objects.h"
#include "synth/mesh_builder.h"
#include "synth/model_objects.h"
#include "synth/real_background.h"
#include "synth/shard_merge.h"
#include "util/error.h"

namespace lchf::synth {
namespace fs = std::filesystem;
namespace {

struct Placed {
  std::shared_ptr<const ObjectModel> model;
  Rigid3d world_from_model;
  int obj_id = 0;  // 0 for table and distractors
};

// A uniformly random rotation (a normalised 4D Gaussian is a uniform unit quaternion).
Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  if (q.norm() < 1e-9) return Eigen::Matrix3d::Identity();
  return q.normalized().toRotationMatrix();
}

// The model at rotation r resting on the support (z = 0) at (x, y).
Rigid3d droppedAt(const ObjectModel& model, const Eigen::Matrix3d& r, double x, double y) {
  double min_z = 1e9;
  for (const auto& v : model.vertices) min_z = std::min(min_z, (r * v.cast<double>()).z());
  return {r, Eigen::Vector3d(x, y, -min_z)};
}

// A pose that rests the model on the table (z = 0) in one of its stable-ish orientations, or at
// any rotation.
Rigid3d restingPose(const ObjectModel& model, std::mt19937_64& rng, double x, double y, bool any_rotation) {
  if (any_rotation) return droppedAt(model, randomRotation(rng), x, y);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  std::uniform_int_distribution<int> orientation(0, 2);
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity();
  const int o = orientation(rng);  // 0 standing, 1 lying on its side, 2 lying on its front
  if (o == 1) tilt = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (o == 2) tilt = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  return droppedAt(model, r, x, y);
}

std::shared_ptr<const ObjectModel> makeTable() {
  MeshBuilder b;
  b.addBox({0, 0, -10}, {1400, 1400, 20}, {120, 100, 80});
  return std::make_shared<ObjectModel>(b.build(0));
}

// A walled bin, 520 x 420 mm inside, 130 mm high walls, floor top at z = 0.
std::shared_ptr<const ObjectModel> makeBin() {
  MeshBuilder b;
  const Rgb grey{90, 110, 130};
  b.addBox({0, 0, -10}, {1400, 1400, 20}, {120, 100, 80});  // the table under the bin
  b.addBox({0, 0, 5}, {560, 460, 10}, grey);                  // bin floor, top at z = 10
  b.addBox({0, 225, 70}, {560, 10, 130}, grey);
  b.addBox({0, -225, 70}, {560, 10, 130}, grey);
  b.addBox({275, 0, 70}, {10, 440, 130}, grey);
  b.addBox({-275, 0, 70}, {10, 440, 130}, grey);
  return std::make_shared<ObjectModel>(b.build(0));
}

std::shared_ptr<const ObjectModel> makeOccluder(double height) {
  MeshBuilder b;
  b.addLathe({{0, 0}, {22, 0}, {22, static_cast<float>(height)}, {0, static_cast<float>(height)}}, 32,
             [](float z) { return z > 150 ? Rgb{200, 200, 210} : Rgb{60, 140, 160}; });
  return std::make_shared<ObjectModel>(b.build(0));
}

// Top of the model's world-space bounding box.
double topOf(const ObjectModel& m, const Rigid3d& world_from_model) {
  double top = -1e9;
  for (const auto& v : m.vertices) top = std::max(top, (world_from_model * v.cast<double>()).z());
  return top;
}

}  // namespace

std::string SceneGeneratorOptions::validate() const {
  if (models_dir.empty() && object_ids.empty()) return "object_ids: at least one object is needed";
  for (int id : object_ids) {
    if (models_dir.empty() && (id < 1 || id > 6)) {
      return "object_ids: " + std::to_string(id) + " is not a bundled object (1 to 6)";
    }
    if (id < 1) return "object_ids: " + std::to_string(id) + " is not an object id (BOP ids start at 1)";
  }
  if (scenes < 1 || scenes > 1000) return "scenes: must be 1 to 1000";
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) return "shard: K/N needs 1 <= K <= N";
  if (shard_count > scenes) return "shard: N must not exceed the number of scenes (each shard generates whole scenes)";
  if (frames_per_scene < 1 || frames_per_scene > 10000) return "frames_per_scene: must be 1 to 10000";
  if (instances_per_object < 1 || instances_per_object > 20) return "instances_per_object: must be 1 to 20";
  if (distractors < 0 || distractors > 50) return "distractors: must be 0 to 50";
  if (foreground_occluders < 0 || foreground_occluders > 5) return "foreground_occluders: must be 0 to 5";
  if (intrinsics.width < 64 || intrinsics.height < 64 || intrinsics.fx <= 0 || intrinsics.fy <= 0) {
    return "intrinsics: image at least 64x64 with positive focal lengths";
  }
  if (camera_distance_mm < 300 || camera_distance_mm > 3000) return "camera_distance_mm: must be 300 to 3000";
  if (depth_scale <= 0) return "depth_scale: must be positive";
  return "";
}

namespace {

// A scene: the support (table or bin), the placed objects and distractors, the foreground
// occluders, and where the camera's sweep starts. The random draws keep their order, so a seed
// gives the same datasets as before scenes could be built without objects.
struct SceneSetup {
  std::vector<Placed> placed;
  double start_azimuth = 0.0;
};

struct ToPlace {
  std::shared_ptr<const ObjectModel> model;
  double radius = 0.0;
  int obj_id = 0;
};

// `background`: the scene stands on a real frame's plane (no support mesh, the area where the
// plane is seen, the occluders between the real camera and the objects); nullptr: our own
// table or bin.
SceneSetup buildScene(const SceneGeneratorOptions& options, const std::vector<ToPlace>& objects,
                      const std::vector<std::shared_ptr<const ObjectModel>>& distractors, std::mt19937_64& rng,
                      const RealBackground* background = nullptr) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double floor_z = options.container == Container::kBin && !background ? 10.0 : 0.0;
  // Where objects may stand: a disc on the table, the bin's inside, the seen part of a real plane.
  Eigen::Vector2d centre(0, 0);
  double half_x = options.container == Container::kBin ? 210.0 : 260.0;
  double half_y = options.container == Container::kBin ? 160.0 : 260.0;
  SceneSetup scene;
  if (background) {
    centre = 0.5 * (background->area_min + background->area_max);
    half_x = std::max(40.0, 0.5 * (background->area_max.x() - background->area_min.x()));
    half_y = std::max(40.0, 0.5 * (background->area_max.y() - background->area_min.y()));
  } else {
    scene.placed.push_back({options.container == Container::kBin ? makeBin() : makeTable(), Rigid3d(), 0});
  }
  struct Footprint {
    Eigen::Vector2d centre;
    double radius, top;
  };
  std::vector<Footprint> footprints;
  // Places a model: on the table, spots are chosen so footprints overlap by at most 30%
  // (objects touch); in the bin, spots may overlap and the model is dropped onto the highest
  // footprint below it, so objects pile up.
  const bool pile = options.container == Container::kBin;
  auto place = [&](const ToPlace& o) {
    Eigen::Vector2d p(0, 0);
    for (int attempt = 0; attempt < 200; ++attempt) {
      // In the bin the whole footprint stays inside the walls; on the table objects may
      // overhang the placement disc a little.
      const double margin = pile ? o.radius : 0.5 * o.radius;
      p = centre + Eigen::Vector2d((2 * uniform(rng) - 1) * std::max(20.0, half_x - margin),
                                   (2 * uniform(rng) - 1) * std::max(20.0, half_y - margin));
      if (!background && options.container == Container::kTable && p.norm() > half_x) continue;
      if (background && !background->showsPlaneAt(p)) continue;
      bool free = true;
      for (const auto& f : footprints) free &= (p - f.centre).norm() > (pile ? 0.35 : 0.7) * (o.radius + f.radius);
      if (free) break;
    }
    Rigid3d pose = restingPose(*o.model, rng, p.x(), p.y(), options.any_rotation);
    double base = floor_z;
    if (pile) {
      for (const auto& f : footprints) {
        if ((p - f.centre).norm() < 0.8 * (o.radius + f.radius)) base = std::max(base, f.top);
      }
    }
    pose.translation.z() += base;
    footprints.push_back({p, o.radius, topOf(*o.model, pose)});
    scene.placed.push_back({o.model, pose, o.obj_id});
  };
  for (const ToPlace& o : objects) place(o);
  for (int i = 0; i < options.distractors; ++i) place({distractors[static_cast<size_t>(i) % distractors.size()], 40.0, 0});

  scene.start_azimuth = 2 * M_PI * uniform(rng);
  // Foreground occluders stand between the sweep and the scene, so some frames see objects
  // partly hidden behind them; on a real frame, between its camera and the objects.
  for (int i = 0; i < options.foreground_occluders; ++i) {
    double a = scene.start_azimuth + 0.5 * M_PI * (i + 0.5) / options.foreground_occluders;
    double r = std::max(half_x, half_y) + (options.container == Container::kBin ? 130.0 : 60.0);
    if (background) {
      const Eigen::Vector3d camera = background->cam_from_support.inverse().translation;
      const Eigen::Vector2d towards = Eigen::Vector2d(camera.x(), camera.y()) - centre;
      a = std::atan2(towards.y(), towards.x()) + 0.6 * (uniform(rng) - 0.5);
      r = std::min(0.45 * towards.norm(), std::max(half_x, half_y) + 40.0);
    }
    double height = 260.0 + 60.0 * uniform(rng);
    // Under a camera looking down from close by, a full-height occluder would fill the view.
    if (background) height = std::min(height, 0.35 * background->cam_from_support.inverse().translation.z());
    scene.placed.push_back({makeOccluder(height), Rigid3d(Eigen::Matrix3d::Identity(),
                            Eigen::Vector3d(centre.x() + r * std::cos(a), centre.y() + r * std::sin(a), 0.0)), 0});
  }
  return scene;
}

// Colour and normals wanted, and with lighting changes a light direction within the cone about
// the default and gains of +-20%.
RenderOptions frameRenderOptions(const SensorOptions& sensor, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  RenderOptions render_options;
  render_options.want_colour = true;
  render_options.want_normals = sensor.grazing_dropout;
  if (sensor.lighting_changes) {
    const double cone = sensor.lighting_cone_deg * M_PI / 180.0;
    const Eigen::Vector3d axis = Eigen::Vector3d(uniform(rng) - 0.5, uniform(rng) - 0.5, 0.0).normalized();
    render_options.light_towards = Eigen::AngleAxisd(cone * uniform(rng), axis) * render_options.light_towards.normalized();
    render_options.ambient *= 0.8 + 0.4 * uniform(rng);
    render_options.diffuse *= 0.8 + 0.4 * uniform(rng);
  }
  return render_options;
}

// Frame f of the scene's handheld sweep, through the sensor model.
RenderResult renderSweepFrame(const SceneGeneratorOptions& options, const SceneSetup& scene, int scene_id, int f,
                              std::mt19937_64& rng, Rigid3d* cam_from_world) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // A handheld sweep: a quarter circle around the scene with wobble in height and aim.
  const double t = options.frames_per_scene > 1 ? double(f) / (options.frames_per_scene - 1) : 0.0;
  const double azimuth = scene.start_azimuth + 0.5 * M_PI * t;
  const double elevation = (40.0 + 12.0 * std::sin(3.0 * t + scene_id) + 4.0 * (uniform(rng) - 0.5)) * M_PI / 180.0;
  const double distance = options.camera_distance_mm * (1.0 + 0.1 * std::sin(2.0 * t) + 0.04 * (uniform(rng) - 0.5));
  const Eigen::Vector3d eye(distance * std::cos(elevation) * std::cos(azimuth),
                            distance * std::cos(elevation) * std::sin(azimuth), distance * std::sin(elevation));
  const Eigen::Vector3d target(30.0 * (uniform(rng) - 0.5), 30.0 * (uniform(rng) - 0.5), 40.0);
  *cam_from_world = lookAt(eye, target);

  std::vector<RenderInstance> instances;
  for (const Placed& p : scene.placed) instances.push_back({p.model.get(), *cam_from_world * p.world_from_model});
  RenderResult r = render(options.intrinsics, instances, frameRenderOptions(options.sensor, rng));
  applyDepthSensorModel(options.sensor, options.intrinsics, r.normals, rng, &r.depth_mm);
  applyColourNoise(options.sensor, rng, &r.colour);
  return r;
}

// The scene's objects on a real frame: rendered with its intrinsics from its camera, the
// sensor model on the rendered pixels only, composited by depth.
RenderResult renderOnBackground(const SceneGeneratorOptions& options, const SceneSetup& scene,
                                const RealBackground& background, std::mt19937_64& rng) {
  std::vector<RenderInstance> instances;
  for (const Placed& p : scene.placed) instances.push_back({p.model.get(), background.cam_from_support * p.world_from_model});
  RenderOptions render_options = frameRenderOptions(options.sensor, rng);
  render_options.want_normals = true;  // also for the grazing dropout's sake below
  RenderResult r = render(background.intrinsics, instances, render_options);
  const cv::Mat clean_depth = r.depth_mm.clone();
  applyDepthSensorModel(options.sensor, background.intrinsics, r.normals, rng, &r.depth_mm);
  applyColourNoise(options.sensor, rng, &r.colour);
  cv::Mat colour, depth;
  compositeOverReal(background.colour, background.depth_mm, r.colour, clean_depth, r.depth_mm, &colour, &depth);
  r.colour = colour;
  r.depth_mm = depth;
  return r;
}

// Domain randomisation on real backgrounds: every distractor of a frame gets a colour of its
// own (uniform hue, varied saturation and value), so the clutter the objects lie among is
// never the same few colours.
std::vector<std::shared_ptr<const ObjectModel>> recolouredDistractors(
    const std::vector<std::shared_ptr<const ObjectModel>>& distractors, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::shared_ptr<const ObjectModel>> out;
  for (const auto& d : distractors) {
    auto m = std::make_shared<ObjectModel>(*d);
    const double h = 6.0 * uniform(rng), sat = 0.2 + 0.8 * uniform(rng), val = 60 + 190 * uniform(rng);
    const double c = val * sat, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), base = val - c;
    const int sector = static_cast<int>(h);
    const double rgb[6][3] = {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}};
    const std::array<uint8_t, 3> colour{static_cast<uint8_t>(base + rgb[sector][0]), static_cast<uint8_t>(base + rgb[sector][1]),
                                        static_cast<uint8_t>(base + rgb[sector][2])};
    m->colours.assign(m->vertices.size(), colour);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<std::shared_ptr<const ObjectModel>> distractorModels() {
  std::vector<std::shared_ptr<const ObjectModel>> distractors;
  for (ObjectModel& m : distractorShapes()) distractors.push_back(std::make_shared<ObjectModel>(std::move(m)));
  return distractors;
}

}  // namespace

GenerationSummary generateDataset(const fs::path& out, const SceneGeneratorOptions& options, ProgressSink* progress) {
  if (const std::string error = options.validate(); !error.empty()) throw std::invalid_argument(error);
  std::vector<BundledObject> chosen;
  if (options.models_dir.empty()) {
    for (int id : options.object_ids) chosen.push_back(bundledObject(id));
  } else {
    chosen = loadModelObjects(options.models_dir, options.object_ids);
  }
  std::vector<RealBackground> backgrounds;
  if (!options.backgrounds_dataset.empty()) {
    backgrounds = loadRealBackgrounds(options.backgrounds_dataset, options.background_frames);
    if (backgrounds.empty()) {
      throw DataError(ErrorKind::kInvalidValue, options.backgrounds_dataset, "", "the dataset has no frames to use as backgrounds");
    }
    for (const RealBackground& b : backgrounds) {
      if (b.colour.size() != backgrounds[0].colour.size()) {
        throw DataError(ErrorKind::kBadImage, options.backgrounds_dataset, "",
                        "background frames of different sizes (scene " + std::to_string(b.scene_id) + " image " +
                            std::to_string(b.im_id) + "); a dataset has one image size");
      }
    }
  }
  writeModelsFolder((out / "models").string(), chosen);
  // The toolkit's evaluation reads models_eval/: the same meshes (ours are the evaluation ones).
  writeModelsFolder((out / "models_eval").string(), chosen);
  // With real backgrounds every frame has its own intrinsics in scene_camera.json (from 421 to
  // 1067 px focal length in our real frames); camera.json keeps the generator's nominal camera
  // at the frames' size, so training views (rendered with it) cost what they do on our own sets.
  Intrinsics dataset_intrinsics = options.intrinsics;
  if (!backgrounds.empty()) {
    dataset_intrinsics.width = backgrounds[0].colour.cols;
    dataset_intrinsics.height = backgrounds[0].colour.rows;
  }
  bop::writeDatasetCamera(out / "camera.json", {dataset_intrinsics, options.depth_scale});

  std::vector<ToPlace> objects;
  for (const BundledObject& o : chosen) {
    const auto model = std::make_shared<ObjectModel>(o.model);
    for (int i = 0; i < options.instances_per_object; ++i) objects.push_back({model, o.info.diameter * 0.4, o.obj_id});
  }
  const auto distractors = distractorModels();

  GenerationSummary summary;
  std::vector<bop::TestTarget> targets;
  auto inShard = [&](int scene_id) { return scene_id % options.shard_count == options.shard_index - 1; };
  int shard_scenes = 0;
  for (int scene_id = 0; scene_id < options.scenes; ++scene_id) shard_scenes += inShard(scene_id);
  const long total_frames = static_cast<long>(shard_scenes) * options.frames_per_scene;
  for (int scene_id = 0; scene_id < options.scenes; ++scene_id) {
    if (!inShard(scene_id)) continue;
    // One generator per scene, seeded from (seed, scene): scenes do not depend on each other.
    std::mt19937_64 rng(options.seed * 1000003ULL + static_cast<uint64_t>(scene_id));
    SceneSetup scene;
    if (backgrounds.empty()) scene = buildScene(options, objects, distractors, rng);
    const bop::SceneLayout layout{out / "test" / bop::id6(scene_id)};
    SceneCameras cameras;
    SceneGt gt;
    SceneGtInfo gt_info;
    for (int f = 0; f < options.frames_per_scene; ++f) {
      Rigid3d cam_from_world;
      Intrinsics intrinsics = options.intrinsics;
      RenderResult r;
      if (backgrounds.empty()) {
        r = renderSweepFrame(options, scene, scene_id, f, rng, &cam_from_world);
      } else {
        const RealBackground& background =
            backgrounds[static_cast<size_t>(scene_id * options.frames_per_scene + f) % backgrounds.size()];
        scene = buildScene(options, objects, recolouredDistractors(distractors, rng), rng, &background);
        r = renderOnBackground(options, scene, background, rng);
        cam_from_world = background.cam_from_support;
        intrinsics = background.intrinsics;
      }
      std::vector<PosedModel> posed;
      std::vector<GtInstance> frame_gt;
      for (const Placed& p : scene.placed) {
        if (p.obj_id == 0) continue;
        posed.push_back({p.model, cam_from_world * p.world_from_model});
        frame_gt.push_back({p.obj_id, cam_from_world * p.world_from_model});
      }
      const std::vector<InstanceVisibility> visibility = computeVisibility(intrinsics, r.depth_mm, posed);
      std::vector<GtInfo> infos;
      for (size_t i = 0; i < visibility.size(); ++i) {
        writeMaskImage(layout.mask(f, static_cast<int>(i)), visibility[i].mask);
        writeMaskImage(layout.maskVisib(f, static_cast<int>(i)), visibility[i].mask_visib);
        infos.push_back(visibility[i].info);
      }
      writeColourImage(layout.rgbPng(f), r.colour);
      writeDepthImage(layout.depth(f), r.depth_mm, options.depth_scale);
      // Frames on real backgrounds share no world: no cam_from_world for them.
      cameras[f] = {Intrinsics::fromMatrix(intrinsics.matrix(), 0, 0), options.depth_scale,
                    backgrounds.empty() ? std::optional<Rigid3d>(cam_from_world) : std::nullopt};
      gt[f] = frame_gt;
      gt_info[f] = infos;
      summary.instances += static_cast<int>(frame_gt.size());
      ++summary.frames;
      reportProgress(progress, "generating frames", summary.frames, total_frames);
    }
    bop::writeSceneCameras(layout.sceneCamera(), cameras);
    bop::writeSceneGt(layout.sceneGt(), gt);
    bop::writeSceneGtInfo(layout.sceneGtInfo(), gt_info);
    const std::vector<bop::TestTarget> scene_targets = bop::bop19Targets(scene_id, gt, gt_info);
    targets.insert(targets.end(), scene_targets.begin(), scene_targets.end());
    ++summary.scenes;
  }
  bop::writeTestTargets(out / "test_targets_bop19.json", targets);  // a shard's: its own scenes
  if (options.shard_count > 1) writeShardRecord(out, options);
  return summary;
}

std::vector<BackgroundFrame> generateBackgroundFrames(const BackgroundFrameOptions& options, ProgressSink* progress) {
  if (options.frames < 0 || options.frames > 1000) throw std::invalid_argument("frames: must be 0 to 1000");
  const auto distractors = distractorModels();
  std::vector<BackgroundFrame> frames;
  // Scenes alternate between a bin and a table, a few frames of each sweep; the first n frames
  // are the same whatever the count asked for.
  constexpr int kFramesPerScene = 4;
  for (int scene_id = 0; static_cast<int>(frames.size()) < options.frames; ++scene_id) {
    SceneGeneratorOptions scene_options;
    scene_options.container = scene_id % 2 == 0 ? Container::kBin : Container::kTable;
    scene_options.distractors = options.distractors;
    scene_options.frames_per_scene = kFramesPerScene;
    scene_options.intrinsics = options.intrinsics;
    std::mt19937_64 rng(options.seed * 1000003ULL + static_cast<uint64_t>(scene_id));
    const SceneSetup scene = buildScene(scene_options, {}, distractors, rng);
    for (int f = 0; f < kFramesPerScene && static_cast<int>(frames.size()) < options.frames; ++f) {
      Rigid3d cam_from_world;
      RenderResult r = renderSweepFrame(scene_options, scene, scene_id, f, rng, &cam_from_world);
      frames.push_back({options.intrinsics, r.colour, r.depth_mm});
      reportProgress(progress, "rendering background frames", static_cast<long>(frames.size()), options.frames);
    }
  }
  return frames;
}

}  // namespace lchf::synth
