#pragma once
// The annotation project: all the work of annotating one BOP scene, kept in a JSON file next to
// it (keypoints, camera registrations, object instances in the world frame, where each pose
// came from, notes). A plain value type with exact equality: the studio wraps every edit in an
// undo command that swaps whole states, and its tests compare states exactly.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf::annotation {

// Where a pose came from.
enum class Provenance {
  kManual,       // typed in or dragged with the gizmo
  kPointPairs,   // rigid fit to model-to-scene point pairs
  kPnp,          // PnP from image points
  kIcp,          // refined by ICP
  kPropagated,   // copied from another instance / frame
  kImported,     // read from existing BOP annotations
  kKeypoints,    // camera: joint keypoint registration
  kReference,    // camera: the reference frame that defines the world
  kTracked,      // camera: automatic tracking (annotation/camera_tracking.h)
  kProposed,     // instance: proposed by the detector, accepted by the user (proposals/)
};
const char* provenanceName(Provenance provenance);
std::optional<Provenance> provenanceFromName(const std::string& name);

inline bool sameTransform(const Rigid3d& a, const Rigid3d& b) {
  return a.rotation == b.rotation && a.translation == b.translation;
}

// What the depth around a click said (see LiftResult); registration weighs the point by it.
struct LiftedPoint {
  Eigen::Vector3d point_in_cam = Eigen::Vector3d::Zero();    // mm
  Eigen::Vector2d depth_gradient = Eigen::Vector2d::Zero();  // dz/du, dz/dv, mm per pixel
  double plane_rmse_mm = 0.0;
  bool operator==(const LiftedPoint& o) const {
    return point_in_cam == o.point_in_cam && depth_gradient == o.depth_gradient && plane_rmse_mm == o.plane_rmse_mm;
  }
};

struct KeypointObservation {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // sub-pixel click, OpenCV convention
  std::optional<LiftedPoint> lifted;                // empty when there was no depth under the click
  bool operator==(const KeypointObservation& o) const { return pixel == o.pixel && lifted == o.lifted; }
};

struct Keypoint {
  std::string label;                               // optional name shown in the studio
  std::map<int, KeypointObservation> observations; // im_id -> where it was clicked
  bool operator==(const Keypoint&) const = default;
};

struct CameraRegistration {
  Rigid3d world_from_cam;
  Provenance provenance = Provenance::kKeypoints;
  std::string timestamp;  // ISO 8601 UTC, when it was set
  bool operator==(const CameraRegistration& o) const {
    return sameTransform(world_from_cam, o.world_from_cam) && provenance == o.provenance && timestamp == o.timestamp;
  }
};

struct ObjectInstance {
  int obj_id = 0;
  Rigid3d world_from_model;
  Provenance provenance = Provenance::kManual;
  std::string timestamp;
  bool operator==(const ObjectInstance& o) const {
    return obj_id == o.obj_id && sameTransform(world_from_model, o.world_from_model) && provenance == o.provenance &&
           timestamp == o.timestamp;
  }
};

// An instance the detector proposed (proposals/instance_proposals.h): detections of several
// frames that agree on one pose in the world. It waits, drawn apart from the instances, until
// the user accepts it (it becomes an ObjectInstance with provenance "proposed") or rejects it.
struct InstanceProposal {
  int obj_id = 0;
  Rigid3d world_from_model;
  std::vector<int> support;  // frames whose detections agree on it (im_ids, ascending)
  int frames_in_view = 0;    // frames the detector ran on that see it: support is out of these
  double score = 0.0;        // mean detector score of the supporting detections
  double fit = 0.0;          // share of its pixels the measured depth confirms (median over frames)
  std::string timestamp;
  bool operator==(const InstanceProposal& o) const {
    return obj_id == o.obj_id && sameTransform(world_from_model, o.world_from_model) && support == o.support &&
           frames_in_view == o.frames_in_view && score == o.score && fit == o.fit && timestamp == o.timestamp;
  }
};

struct AnnotationProject {
  static constexpr int kFormatVersion = 1;

  std::filesystem::path dataset_root;  // as given; relative paths are relative to the project file
  std::string split = "test";
  int scene_id = 0;
  int reference_im_id = 0;  // its camera defines the world frame
  std::map<int, Keypoint> keypoints;             // keypoint id ->
  std::map<int, CameraRegistration> cameras;     // im_id -> registered frames only
  std::map<int, ObjectInstance> instances;       // instance id ->
  std::map<int, InstanceProposal> proposals;     // proposal id -> (pending: neither accepted nor rejected)
  std::string notes;

  bool operator==(const AnnotationProject&) const = default;

  int nextKeypointId() const { return keypoints.empty() ? 1 : keypoints.rbegin()->first + 1; }
  int nextInstanceId() const { return instances.empty() ? 1 : instances.rbegin()->first + 1; }
  int nextProposalId() const { return proposals.empty() ? 1 : proposals.rbegin()->first + 1; }
};

// Where the studio and `lchf track` keep a scene's project: beside its images.
inline std::filesystem::path defaultProjectFile(const std::filesystem::path& scene_dir) {
  return scene_dir / "lchf_annotation.json";
}

// Now as ISO 8601 UTC with seconds ("2026-12-15T01:05:43Z"), for provenance timestamps.
std::string timestampNow();

// The project file is JSON: {"format": "lchf-annotation-project", "version": 1, ...}.
// Written atomically (a crash mid-save leaves the previous file). Loading throws DataError
// naming the file and the entry: malformed JSON, a foreign file, a newer version, wrong types,
// rotations that are not rotations, keypoints seen twice in one frame.
void saveProject(const std::filesystem::path& path, const AnnotationProject& project);
AnnotationProject loadProject(const std::filesystem::path& path);

}  // namespace lchf::annotation
