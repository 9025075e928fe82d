#include "annotation/project_registration.h"

namespace lchf::annotation {

std::vector<KeypointSighting> sightingsOf(const AnnotationProject& project) {
  std::vector<KeypointSighting> sightings;
  for (const auto& [id, keypoint] : project.keypoints) {
    for (const auto& [im_id, o] : keypoint.observations) {
      if (o.lifted) {
        sightings.push_back({id, im_id, o.pixel, o.lifted->point_in_cam, o.lifted->depth_gradient, o.lifted->plane_rmse_mm});
      }
    }
  }
  return sightings;
}

namespace {

// Cameras in the registration's world (the reference camera) set in the project's world: when
// the project already has one (its reference has a camera, e.g. imported), anchored to it, so
// instances already placed stay where they are.
void setCameras(AnnotationProject* project, const std::map<int, Rigid3d>& reference_from_cam, Provenance provenance,
                const std::string& timestamp) {
  Rigid3d world_from_reference;
  if (const auto it = project->cameras.find(project->reference_im_id); it != project->cameras.end()) {
    world_from_reference = it->second.world_from_cam;
  }
  for (const auto& [im_id, pose] : reference_from_cam) {
    project->cameras[im_id] = {world_from_reference * pose, im_id == project->reference_im_id ? Provenance::kReference : provenance,
                               timestamp};
  }
}

}  // namespace

void applyRegistration(AnnotationProject* project, const RegistrationResult& result, const std::string& timestamp) {
  setCameras(project, result.world_from_cam, Provenance::kKeypoints, timestamp);
}

void applyTracking(AnnotationProject* project, const TrackingResult& result, const std::string& timestamp) {
  setCameras(project, result.world_from_cam, Provenance::kTracked, timestamp);
}

std::vector<TrackingFrame> trackingFramesOf(const Dataset& dataset, int scene_id, ProgressSink* progress) {
  const std::vector<int> ids = dataset.scene(scene_id)->imageIds();
  std::vector<TrackingFrame> frames;
  for (size_t i = 0; i < ids.size(); ++i) {
    reportProgress(progress, "reading frames", static_cast<long>(i), static_cast<long>(ids.size()));
    Frame f = dataset.loadFrame(scene_id, ids[i]);
    frames.push_back({ids[i], std::move(f.colour), std::move(f.depth_mm), f.camera.intrinsics});
  }
  return frames;
}

}  // namespace lchf::annotation
