// Reading and writing the annotation project file.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>
#include <set>

#include "annotation/project.h"
#include "dataset/json_fields.h"

namespace lchf::annotation {
namespace fs = std::filesystem;
using json_fields::Cursor;
using json_fields::json;

namespace {

constexpr const char* kFormatName = "lchf-annotation-project";

// Poses are stored as computed, not re-orthonormalised on reading, so that save then load gives
// back the identical state (the undo history and its tests depend on it). A matrix more than
// this far from a rotation was not written by us.
constexpr double kProjectRotationTolerance = 1e-6;

json poseToJson(const Rigid3d& pose) {
  return {{"R", json_fields::matrixToJsonRowMajor(pose.rotation)}, {"t", json_fields::vectorToJson(pose.translation)}};
}

Rigid3d readPose(const Cursor& c) {
  c.requireObject();
  const Eigen::Matrix3d r = c.field("R").matrix3RowMajor();
  const RotationCheck check = checkRotation(r);
  if (!check.isRotation(kProjectRotationTolerance)) {
    c.field("R").fail(ErrorKind::kNotARotation, "not a rotation matrix (max |R^T R - I| = " +
                                                    std::to_string(check.orthogonality_error) +
                                                    ", det = " + std::to_string(check.determinant) + ")");
  }
  return {r, c.field("t").vector3()};
}

Eigen::Vector2d readVector2(const Cursor& c) {
  const std::vector<double> v = c.numbers(2);
  return {v[0], v[1]};
}

std::string readString(const Cursor& c) {
  if (!c.node().is_string()) c.fail(ErrorKind::kWrongType, "expected a string");
  return c.node().get<std::string>();
}

int readInt(const Cursor& c) {
  const long v = c.integer();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    c.fail(ErrorKind::kInvalidValue, "integer out of range");
  }
  return static_cast<int>(v);
}

int readId(const Cursor& c) {
  const int v = readInt(c);
  if (v < 0) c.fail(ErrorKind::kInvalidValue, "ids must not be negative");
  return v;
}

Provenance readProvenance(const Cursor& c) {
  const std::string name = readString(c);
  const std::optional<Provenance> p = provenanceFromName(name);
  if (!p) c.fail(ErrorKind::kInvalidValue, "unknown provenance '" + name + "'");
  return *p;
}

}  // namespace

const char* provenanceName(Provenance p) {
  switch (p) {
    case Provenance::kManual: return "manual";
    case Provenance::kPointPairs: return "point_pairs";
    case Provenance::kPnp: return "pnp";
    case Provenance::kIcp: return "icp";
    case Provenance::kPropagated: return "propagated";
    case Provenance::kImported: return "imported";
    case Provenance::kKeypoints: return "keypoints";
    case Provenance::kReference: return "reference";
    case Provenance::kTracked: return "tracked";
    case Provenance::kProposed: return "proposed";
  }
  return "manual";
}

std::optional<Provenance> provenanceFromName(const std::string& name) {
  for (Provenance p : {Provenance::kManual, Provenance::kPointPairs, Provenance::kPnp, Provenance::kIcp,
                       Provenance::kPropagated, Provenance::kImported, Provenance::kKeypoints, Provenance::kReference, Provenance::kTracked,
                       Provenance::kProposed}) {
    if (name == provenanceName(p)) return p;
  }
  return std::nullopt;
}

std::string timestampNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

void saveProject(const fs::path& path, const AnnotationProject& p) {
  json keypoints = json::array();
  for (const auto& [id, k] : p.keypoints) {
    json observations = json::array();
    for (const auto& [im_id, o] : k.observations) {
      json entry = {{"im_id", im_id}, {"pixel", {o.pixel.x(), o.pixel.y()}}};
      entry["lifted"] = nullptr;
      if (o.lifted) {
        entry["lifted"] = {{"point_in_cam", json_fields::vectorToJson(o.lifted->point_in_cam)},
                           {"depth_gradient", {o.lifted->depth_gradient.x(), o.lifted->depth_gradient.y()}},
                           {"plane_rmse_mm", o.lifted->plane_rmse_mm}};
      }
      observations.push_back(std::move(entry));
    }
    keypoints.push_back({{"id", id}, {"label", k.label}, {"observations", std::move(observations)}});
  }
  json cameras = json::array();
  for (const auto& [im_id, c] : p.cameras) {
    cameras.push_back({{"im_id", im_id},
                       {"world_from_cam", poseToJson(c.world_from_cam)},
                       {"provenance", provenanceName(c.provenance)},
                       {"timestamp", c.timestamp}});
  }
  json instances = json::array();
  for (const auto& [id, i] : p.instances) {
    instances.push_back({{"instance_id", id},
                         {"obj_id", i.obj_id},
                         {"world_from_model", poseToJson(i.world_from_model)},
                         {"provenance", provenanceName(i.provenance)},
                         {"timestamp", i.timestamp}});
  }
  json proposals = json::array();
  for (const auto& [id, q] : p.proposals) {
    proposals.push_back({{"proposal_id", id},
                         {"obj_id", q.obj_id},
                         {"world_from_model", poseToJson(q.world_from_model)},
                         {"support", q.support},
                         {"frames_in_view", q.frames_in_view},
                         {"score", q.score},
                         {"fit", q.fit},
                         {"timestamp", q.timestamp}});
  }
  const json root = {{"format", kFormatName},
                     {"version", AnnotationProject::kFormatVersion},
                     {"dataset_root", p.dataset_root.generic_string()},
                     {"split", p.split},
                     {"scene_id", p.scene_id},
                     {"reference_im_id", p.reference_im_id},
                     {"keypoints", std::move(keypoints)},
                     {"cameras", std::move(cameras)},
                     {"instances", std::move(instances)},
                     {"proposals", std::move(proposals)},
                     {"notes", p.notes}};
  json_fields::writeJsonAtomically(path, root);
}

AnnotationProject loadProject(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  const Cursor top(path, root);
  top.requireObject();
  if (!top.has("format") || !root["format"].is_string() || root["format"].get<std::string>() != kFormatName) {
    top.fail(ErrorKind::kInvalidValue, std::string("not an annotation project (no \"format\": \"") + kFormatName + "\")");
  }
  const long version = top.field("version").integer();
  if (version > AnnotationProject::kFormatVersion) {
    top.field("version").fail(ErrorKind::kInvalidValue,
                              "written by a newer version (format " + std::to_string(version) + ", this build reads up to " +
                                  std::to_string(AnnotationProject::kFormatVersion) + ")");
  }
  if (version < 1) top.field("version").fail(ErrorKind::kInvalidValue, "format version must be at least 1");

  AnnotationProject p;
  p.dataset_root = readString(top.field("dataset_root"));
  p.split = readString(top.field("split"));
  p.scene_id = readId(top.field("scene_id"));
  p.reference_im_id = readId(top.field("reference_im_id"));
  p.notes = top.has("notes") ? readString(top.field("notes")) : "";

  const Cursor keypoints = top.field("keypoints");
  for (size_t i = 0; i < keypoints.arraySize(); ++i) {
    const Cursor k = keypoints.element(i);
    k.requireObject();
    const int id = readId(k.field("id"));
    if (p.keypoints.count(id)) k.field("id").fail(ErrorKind::kInvalidValue, "keypoint id " + std::to_string(id) + " appears twice");
    Keypoint keypoint;
    keypoint.label = k.has("label") ? readString(k.field("label")) : "";
    const Cursor observations = k.field("observations");
    for (size_t j = 0; j < observations.arraySize(); ++j) {
      const Cursor o = observations.element(j);
      o.requireObject();
      const int im_id = readId(o.field("im_id"));
      if (keypoint.observations.count(im_id)) {
        o.field("im_id").fail(ErrorKind::kInvalidValue, "keypoint seen twice in frame " + std::to_string(im_id));
      }
      KeypointObservation observation;
      observation.pixel = readVector2(o.field("pixel"));
      if (o.has("lifted") && !o.field("lifted").node().is_null()) {
        const Cursor l = o.field("lifted");
        l.requireObject();
        const Eigen::Vector3d p = l.field("point_in_cam").vector3();
        if (!(p.z() > 0.0)) l.field("point_in_cam").fail(ErrorKind::kInvalidValue, "point must be in front of the camera (z > 0)");
        const double rmse = l.field("plane_rmse_mm").number();
        if (rmse < 0.0) l.field("plane_rmse_mm").fail(ErrorKind::kInvalidValue, "must not be negative");
        observation.lifted = LiftedPoint{p, readVector2(l.field("depth_gradient")), rmse};
      }
      keypoint.observations[im_id] = observation;
    }
    p.keypoints[id] = std::move(keypoint);
  }

  const Cursor cameras = top.field("cameras");
  for (size_t i = 0; i < cameras.arraySize(); ++i) {
    const Cursor c = cameras.element(i);
    c.requireObject();
    const int im_id = readId(c.field("im_id"));
    if (p.cameras.count(im_id)) c.field("im_id").fail(ErrorKind::kInvalidValue, "frame " + std::to_string(im_id) + " registered twice");
    p.cameras[im_id] = {readPose(c.field("world_from_cam")), readProvenance(c.field("provenance")),
                        readString(c.field("timestamp"))};
  }

  const Cursor instances = top.field("instances");
  for (size_t i = 0; i < instances.arraySize(); ++i) {
    const Cursor c = instances.element(i);
    c.requireObject();
    const int id = readId(c.field("instance_id"));
    if (p.instances.count(id)) c.field("instance_id").fail(ErrorKind::kInvalidValue, "instance id " + std::to_string(id) + " appears twice");
    const int obj_id = readInt(c.field("obj_id"));
    if (obj_id < 1) c.field("obj_id").fail(ErrorKind::kInvalidValue, "obj_id must be positive");
    p.instances[id] = {obj_id, readPose(c.field("world_from_model")), readProvenance(c.field("provenance")),
                       readString(c.field("timestamp"))};
  }

  // Pending proposals; files written before proposals existed have none.
  if (top.has("proposals")) {
    const Cursor proposals = top.field("proposals");
    for (size_t i = 0; i < proposals.arraySize(); ++i) {
      const Cursor c = proposals.element(i);
      c.requireObject();
      const int id = readId(c.field("proposal_id"));
      if (p.proposals.count(id)) c.field("proposal_id").fail(ErrorKind::kInvalidValue, "proposal id " + std::to_string(id) + " appears twice");
      InstanceProposal q;
      q.obj_id = readInt(c.field("obj_id"));
      if (q.obj_id < 1) c.field("obj_id").fail(ErrorKind::kInvalidValue, "obj_id must be positive");
      q.world_from_model = readPose(c.field("world_from_model"));
      const Cursor support = c.field("support");
      for (size_t j = 0; j < support.arraySize(); ++j) q.support.push_back(readId(support.element(j)));
      if (!std::is_sorted(q.support.begin(), q.support.end()) ||
          std::adjacent_find(q.support.begin(), q.support.end()) != q.support.end()) {
        support.fail(ErrorKind::kInvalidValue, "frames must be distinct and ascending");
      }
      q.frames_in_view = readId(c.field("frames_in_view"));
      q.score = c.field("score").number();
      q.fit = c.field("fit").number();
      if (!(q.fit >= 0.0 && q.fit <= 1.0)) c.field("fit").fail(ErrorKind::kInvalidValue, "must be in [0, 1]");
      q.timestamp = readString(c.field("timestamp"));
      p.proposals[id] = std::move(q);
    }
  }
  return p;
}

}  // namespace lchf::annotation
