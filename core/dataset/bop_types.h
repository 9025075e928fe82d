#pragma once
// The records of the BOP dataset format, field for field
// (bop_toolkit/docs/bop_datasets_format.md). Units: millimetres, pixels.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"

namespace lchf {

struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  bool operator==(const ContinuousSymmetry&) const = default;
};

// One entry of models_info.json.
struct ModelInfo {
  double diameter = 0.0;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();   // min_x, min_y, min_z
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // size_x, size_y, size_z
  std::vector<Rigid3d> symmetries_discrete;         // model_from_model, stored as 4x4 row-major
  std::vector<ContinuousSymmetry> symmetries_continuous;

  bool isSymmetric() const { return !symmetries_discrete.empty() || !symmetries_continuous.empty(); }
};
using ModelsInfo = std::map<int, ModelInfo>;  // obj_id -> info

// One entry of scene_camera.json.
struct SceneCamera {
  Intrinsics intrinsics;  // from cam_K; width/height from camera.json when known
  double depth_scale = 1.0;  // depth_mm = stored value * depth_scale
  std::optional<Rigid3d> cam_from_world;  // cam_R_w2c, cam_t_w2c
};

// One instance in scene_gt.json.
struct GtInstance {
  int obj_id = 0;
  Rigid3d cam_from_model;  // cam_R_m2c, cam_t_m2c
};

struct BBox {
  int x = 0, y = 0, width = 0, height = 0;  // BOP: [x, y, w, h]; -1s when not visible
  bool operator==(const BBox&) const = default;
};

// One instance in scene_gt_info.json.
struct GtInfo {
  BBox bbox_obj;
  BBox bbox_visib;
  long px_count_all = 0;
  long px_count_valid = 0;
  long px_count_visib = 0;
  double visib_fract = 0.0;
  bool operator==(const GtInfo&) const = default;
};

// camera.json at the dataset root.
struct DatasetCamera {
  Intrinsics intrinsics;
  double depth_scale = 1.0;
};

using SceneCameras = std::map<int, SceneCamera>;             // im_id -> camera
using SceneGt = std::map<int, std::vector<GtInstance>>;      // im_id -> instances
using SceneGtInfo = std::map<int, std::vector<GtInfo>>;      // im_id -> per-instance info

}  // namespace lchf
