#pragma once
// Training data of one object (LCHF Sec. 3.1 "Training data"): renders of its mesh from the
// vertices of a subdivided icosahedron, their modalities, and patches sampled on the object,
// each with its vote: the offset to the object centre and the object's rotation.
//
// Votes are stored in the patch's ray frame (the rotation that takes the optical axis to the
// ray through the patch centre): a patch seen off-centre at test time then votes with the
// offset and rotation it would have had on the axis, which keeps the votes consistent across
// the image instead of only near its centre.
#include <Eigen/Geometry>
#include <vector>

#include "geometry/camera.h"
#include "lchf/patch.h"
#include "model/object_model.h"
#include "render/viewpoints.h"
#include "util/progress.h"

namespace lchf::detector {

struct TrainingView {
  Intrinsics intrinsics;  // of the crop
  Modalities modalities;  // cropped to the object plus a margin
};

struct TrainingPatch {
  int view = 0;
  cv::Point centre;                  // in the view's crop
  PatchTemplate templ;
  Eigen::Vector3f offset_in_ray;     // object centre minus patch point, ray frame, mm
  Eigen::Quaternionf rotation_in_ray;  // ray_from_model
};

struct TrainingDataOptions {
  ViewpointOptions viewpoints;           // default: level 2 (162 views), one radius
  Intrinsics camera{575.0, 575.0, 319.5, 239.5, 640, 480};
  int patch_stride_px = 8;               // patch centres on the object, every n pixels
  ModalityOptions modalities;
  // Beyond the paper: the training renders pass through the same depth-sensor model as the
  // generated test frames (axial noise, disparity quantisation, dropout at edges and grazing
  // angles) and get colour noise, so the normals and the z-check learn from depth as a sensor
  // gives it, not a clean z-buffer. Deterministic for the forest's seed.
  bool simulate_sensor = false;
  uint64_t sensor_seed = 1;
  std::string validate() const;
};

struct TrainingData {
  std::vector<TrainingView> views;
  std::vector<TrainingPatch> patches;
};

// The rotation taking the optical axis (0, 0, 1) to the ray through camera-frame point p.
Eigen::Quaternionf rayFrame(const Eigen::Vector3f& point_in_cam);

TrainingData buildTrainingData(const ObjectModel& model, const TrainingDataOptions& options,
                               const PatchOptions& patch_options, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
