#include "annotation/bop_export.h"

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "dataset/images.h"
#include "render/visibility.h"
#include "util/error.h"

namespace lchf::annotation {
namespace fs = std::filesystem;

namespace {

void copyIfPresent(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(from, ec)) return;
  fs::create_directories(to.parent_path(), ec);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw DataError(ErrorKind::kWriteFailed, to, "", "could not copy " + from.string() + ": " + ec.message());
}

// Masks of an earlier export of this frame would otherwise stay behind when instances were
// deleted since.
void removeOldMasks(const fs::path& folder, int im_id) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  const std::string prefix = bop::id6(im_id) + "_";
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".png") fs::remove(entry.path(), ec);
  }
}

}  // namespace

ExportSummary exportBopScene(const AnnotationProject& project, const Dataset& dataset, const fs::path& scene_dir,
                             const ExportOptions& options) {
  const std::shared_ptr<const Scene> scene = dataset.scene(project.scene_id);
  const bop::SceneLayout out{scene_dir};
  std::error_code ec;
  const bool in_place = fs::equivalent(scene_dir, scene->layout.dir, ec) && !ec;
  struct Placed {
    int obj_id;
    std::shared_ptr<const ObjectModel> model;
    Rigid3d world_from_model;
  };
  std::vector<Placed> instances;  // in instance-id order: the gt index of every frame
  for (const auto& [id, instance] : project.instances) {
    instances.push_back({instance.obj_id, dataset.model(instance.obj_id), instance.world_from_model});
  }
  ExportSummary summary;
  SceneCameras cameras;
  SceneGt gt;
  SceneGtInfo gt_info;
  for (int im_id : scene->imageIds()) {
    SceneCamera camera = scene->cameras.at(im_id);
    if (!in_place && options.copy_images) {
      copyIfPresent(scene->layout.rgbPng(im_id), out.rgbPng(im_id));
      copyIfPresent(scene->layout.rgbJpg(im_id), out.rgbJpg(im_id));
      copyIfPresent(scene->layout.gray(im_id), out.gray(im_id));
      copyIfPresent(scene->layout.depth(im_id), out.depth(im_id));
    }
    const auto registration = project.cameras.find(im_id);
    if (registration == project.cameras.end()) {
      camera.cam_from_world.reset();
      cameras[im_id] = camera;
      summary.unregistered.push_back(im_id);
      continue;
    }
    const Rigid3d cam_from_world = registration->second.world_from_cam.inverse();
    camera.cam_from_world = cam_from_world;
    cameras[im_id] = camera;

    const Frame frame = dataset.loadFrame(project.scene_id, im_id);
    std::vector<PosedModel> posed;
    std::vector<GtInstance> frame_gt;
    for (const Placed& p : instances) {
      const Rigid3d cam_from_model = cam_from_world * p.world_from_model;
      posed.push_back({p.model, cam_from_model});
      frame_gt.push_back({p.obj_id, cam_from_model});
    }
    // Without measured depth every rendered pixel counts as visible (bop19's rule for pixels
    // with no measurement).
    const cv::Mat depth = frame.hasDepth() ? frame.depth_mm
                                           : cv::Mat::zeros(frame.camera.intrinsics.height, frame.camera.intrinsics.width, CV_32F);
    const std::vector<InstanceVisibility> visibility =
        computeVisibility(frame.camera.intrinsics, depth, posed, options.visibility_delta_mm);
    removeOldMasks(scene_dir / "mask", im_id);
    removeOldMasks(scene_dir / "mask_visib", im_id);
    std::vector<GtInfo> infos;
    for (size_t i = 0; i < visibility.size(); ++i) {
      writeMaskImage(out.mask(im_id, static_cast<int>(i)), visibility[i].mask);
      writeMaskImage(out.maskVisib(im_id, static_cast<int>(i)), visibility[i].mask_visib);
      infos.push_back(visibility[i].info);
    }
    gt[im_id] = std::move(frame_gt);
    gt_info[im_id] = std::move(infos);
    ++summary.frames;
    summary.instances += static_cast<int>(visibility.size());
  }
  bop::writeSceneCameras(out.sceneCamera(), cameras);
  bop::writeSceneGt(out.sceneGt(), gt);
  bop::writeSceneGtInfo(out.sceneGtInfo(), gt_info);
  return summary;
}

AnnotationProject importBopScene(const Dataset& dataset, int scene_id, int reference_im_id) {
  const std::shared_ptr<const Scene> scene = dataset.scene(scene_id);
  const std::vector<int> ids = scene->imageIds();
  if (ids.empty()) {
    throw DataError(ErrorKind::kInvalidValue, scene->layout.sceneCamera(), "", "the scene has no images");
  }
  if (reference_im_id < 0) reference_im_id = ids.front();
  const auto reference = scene->cameras.find(reference_im_id);
  if (reference == scene->cameras.end()) {
    throw DataError(ErrorKind::kMissingField, scene->layout.sceneCamera(), "'" + std::to_string(reference_im_id) + "'",
                    "reference frame is not in the scene");
  }
  AnnotationProject project;
  project.dataset_root = dataset.root();
  project.split = dataset.split();
  project.scene_id = scene_id;
  project.reference_im_id = reference_im_id;
  const std::string now = timestampNow();
  if (reference->second.cam_from_world) {
    for (const auto& [im_id, camera] : scene->cameras) {
      if (camera.cam_from_world) project.cameras[im_id] = {camera.cam_from_world->inverse(), Provenance::kImported, now};
    }
  } else {
    project.cameras[reference_im_id] = {Rigid3d(), Provenance::kReference, now};
  }
  const Rigid3d world_from_reference = project.cameras.at(reference_im_id).world_from_cam;
  if (const auto gt = scene->gt.find(reference_im_id); gt != scene->gt.end()) {
    for (const GtInstance& g : gt->second) {
      project.instances[project.nextInstanceId()] = {g.obj_id, world_from_reference * g.cam_from_model,
                                                     Provenance::kImported, now};
    }
  }
  return project;
}

}  // namespace lchf::annotation
