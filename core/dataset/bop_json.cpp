#include "dataset/bop_json.h"

#include <cmath>
#include <map>

#include "dataset/json_fields.h"

namespace lchf::bop {
namespace fs = std::filesystem;
using json_fields::Cursor;
using json_fields::json;

namespace {

BBox readBBox(const Cursor& cursor) {
  const std::vector<double> v = cursor.numbers(4);
  for (double x : v) {
    // The range first: casting a double beyond int's range is undefined (found by tests/fuzz).
    if (!(std::abs(x) <= 1e9)) cursor.fail(ErrorKind::kInvalidValue, "bbox values must lie within +-1e9 pixels");
    if (x != static_cast<int>(x)) cursor.fail(ErrorKind::kWrongType, "bbox values must be integers");
  }
  return {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
          static_cast<int>(v[3])};
}

json bboxToJson(const BBox& b) { return json::array({b.x, b.y, b.width, b.height}); }

Rigid3d readSymmetry4x4(const Cursor& cursor) {
  const std::vector<double> v = cursor.numbers(16);
  Eigen::Matrix3d r;
  r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  const Eigen::Vector3d t(v[3], v[7], v[11]);
  if (v[12] != 0.0 || v[13] != 0.0 || v[14] != 0.0 || v[15] != 1.0) {
    cursor.fail(ErrorKind::kInvalidValue, "last row of a 4x4 rigid transform must be 0 0 0 1");
  }
  const RotationCheck check = checkRotation(r);
  if (!check.isRotation(kStoredRotationTolerance)) cursor.fail(ErrorKind::kNotARotation, "rotation part is not a rotation");
  return {nearestRotation(r), t};
}

// Top level of scene_*.json and models_info.json: an object keyed by integer ids.
template <typename Fn>
void forEachIdEntry(const fs::path& path, const json& root, Fn&& fn) {
  Cursor top(path, root);
  top.requireObject();
  std::map<int, std::string> seen;  // id -> its key: "0" and "000" are one id
  for (auto it = root.begin(); it != root.end(); ++it) {
    const int id = json_fields::parseIdKey(path, it.key());
    if (const auto [at, fresh] = seen.emplace(id, it.key()); !fresh) {
      throw DataError(ErrorKind::kInvalidValue, path, "'" + it.key() + "'",
                      "id " + std::to_string(id) + " appears twice (as '" + at->second + "' and '" + it.key() + "')");
    }
    fn(id, Cursor(path, it.value(), "'" + it.key() + "'"));
  }
}

}  // namespace

ModelsInfo readModelsInfo(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  ModelsInfo models;
  forEachIdEntry(path, root, [&](int id, const Cursor& entry) {
    ModelInfo info;
    info.diameter = entry.field("diameter").positiveNumber();
    info.min = {entry.field("min_x").number(), entry.field("min_y").number(),
                entry.field("min_z").number()};
    info.size = {entry.field("size_x").number(), entry.field("size_y").number(),
                 entry.field("size_z").number()};
    if (info.size.minCoeff() < 0.0) entry.fail(ErrorKind::kInvalidValue, "negative size");
    if (entry.has("symmetries_discrete")) {
      const Cursor list = entry.field("symmetries_discrete");
      for (size_t i = 0; i < list.arraySize(); ++i) {
        info.symmetries_discrete.push_back(readSymmetry4x4(list.element(i)));
      }
    }
    if (entry.has("symmetries_continuous")) {
      const Cursor list = entry.field("symmetries_continuous");
      for (size_t i = 0; i < list.arraySize(); ++i) {
        const Cursor sym = list.element(i);
        ContinuousSymmetry s{sym.field("axis").vector3(), sym.field("offset").vector3()};
        if (s.axis.norm() < 1e-9) sym.fail(ErrorKind::kInvalidValue, "axis has zero length");
        info.symmetries_continuous.push_back(s);
      }
    }
    models[id] = std::move(info);
  });
  return models;
}

SceneCameras readSceneCameras(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  SceneCameras cameras;
  forEachIdEntry(path, root, [&](int im_id, const Cursor& entry) {
    SceneCamera camera;
    const Cursor k_cursor = entry.field("cam_K");
    const Eigen::Matrix3d k = k_cursor.matrix3RowMajor();
    if (k(0, 0) <= 0.0 || k(1, 1) <= 0.0 || k(2, 2) != 1.0 || k(1, 0) != 0.0 || k(2, 0) != 0.0 ||
        k(2, 1) != 0.0) {
      k_cursor.fail(ErrorKind::kInvalidValue,
                    "not a pinhole matrix [fx s cx; 0 fy cy; 0 0 1] with positive focal lengths");
    }
    // A focal length or principal point beyond a million pixels is no camera; such values
    // (1e308) overflowed integer casts in the detector's discs.
    if (k(0, 0) > 1e6 || k(1, 1) > 1e6 || std::abs(k(0, 2)) > 1e6 || std::abs(k(1, 2)) > 1e6 || std::abs(k(0, 1)) > 1e6) {
      k_cursor.fail(ErrorKind::kInvalidValue, "focal lengths and principal point must be within a million pixels");
    }
    camera.intrinsics = Intrinsics::fromMatrix(k, 0, 0);
    camera.depth_scale = entry.field("depth_scale").positiveNumber();
    if (camera.depth_scale < 1e-6 || camera.depth_scale > 1e3) {
      entry.field("depth_scale").fail(ErrorKind::kInvalidValue, "must be within 1e-6 and 1000 mm per unit");
    }
    const bool has_r = entry.has("cam_R_w2c"), has_t = entry.has("cam_t_w2c");
    if (has_r != has_t) {
      entry.fail(ErrorKind::kMissingField, "cam_R_w2c and cam_t_w2c must be given together");
    }
    if (has_r) {
      camera.cam_from_world =
          Rigid3d(entry.field("cam_R_w2c").rotation(), entry.field("cam_t_w2c").vector3());
    }
    cameras[im_id] = camera;
  });
  return cameras;
}

SceneGt readSceneGt(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  SceneGt gt;
  forEachIdEntry(path, root, [&](int im_id, const Cursor& entry) {
    std::vector<GtInstance> instances;
    for (size_t i = 0; i < entry.arraySize(); ++i) {
      const Cursor inst = entry.element(i);
      GtInstance instance;
      instance.obj_id = static_cast<int>(inst.field("obj_id").integer());
      instance.cam_from_model =
          Rigid3d(inst.field("cam_R_m2c").rotation(), inst.field("cam_t_m2c").vector3());
      instances.push_back(instance);
    }
    gt[im_id] = std::move(instances);
  });
  return gt;
}

SceneGtInfo readSceneGtInfo(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  SceneGtInfo all;
  forEachIdEntry(path, root, [&](int im_id, const Cursor& entry) {
    std::vector<GtInfo> infos;
    for (size_t i = 0; i < entry.arraySize(); ++i) {
      const Cursor c = entry.element(i);
      GtInfo info;
      info.bbox_obj = readBBox(c.field("bbox_obj"));
      info.bbox_visib = readBBox(c.field("bbox_visib"));
      info.px_count_all = c.field("px_count_all").integer();
      info.px_count_valid = c.field("px_count_valid").integer();
      info.px_count_visib = c.field("px_count_visib").integer();
      info.visib_fract = c.field("visib_fract").number();
      if (info.visib_fract < 0.0 || info.visib_fract > 1.0) {
        c.field("visib_fract").fail(ErrorKind::kInvalidValue, "must be in [0, 1]");
      }
      infos.push_back(info);
    }
    all[im_id] = std::move(infos);
  });
  return all;
}

DatasetCamera readDatasetCamera(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  const Cursor c(path, root);
  DatasetCamera camera;
  camera.intrinsics.fx = c.field("fx").positiveNumber();
  camera.intrinsics.fy = c.field("fy").positiveNumber();
  camera.intrinsics.cx = c.field("cx").number();
  camera.intrinsics.cy = c.field("cy").number();
  camera.intrinsics.width = static_cast<int>(c.field("width").integer());
  camera.intrinsics.height = static_cast<int>(c.field("height").integer());
  if (camera.intrinsics.width <= 0 || camera.intrinsics.height <= 0) {
    c.fail(ErrorKind::kInvalidValue, "width and height must be positive");
  }
  camera.depth_scale = c.has("depth_scale") ? c.field("depth_scale").positiveNumber() : 1.0;
  return camera;
}

void writeModelsInfo(const fs::path& path, const ModelsInfo& models) {
  json root = json::object();
  for (const auto& [id, info] : models) {
    json e = {{"diameter", info.diameter},  {"min_x", info.min.x()},   {"min_y", info.min.y()},
              {"min_z", info.min.z()},      {"size_x", info.size.x()}, {"size_y", info.size.y()},
              {"size_z", info.size.z()}};
    if (!info.symmetries_discrete.empty()) {
      json list = json::array();
      for (const Rigid3d& s : info.symmetries_discrete) {
        json m = json::array();
        const Eigen::Matrix4d mat = s.matrix();
        for (int r = 0; r < 4; ++r)
          for (int col = 0; col < 4; ++col) m.push_back(mat(r, col));
        list.push_back(m);
      }
      e["symmetries_discrete"] = list;
    }
    if (!info.symmetries_continuous.empty()) {
      json list = json::array();
      for (const ContinuousSymmetry& s : info.symmetries_continuous) {
        list.push_back({{"axis", json_fields::vectorToJson(s.axis)},
                        {"offset", json_fields::vectorToJson(s.offset)}});
      }
      e["symmetries_continuous"] = list;
    }
    root[std::to_string(id)] = e;
  }
  json_fields::writeJsonAtomically(path, root);
}

void writeSceneCameras(const fs::path& path, const SceneCameras& cameras) {
  json root = json::object();
  for (const auto& [im_id, camera] : cameras) {
    json e = {{"cam_K", json_fields::matrixToJsonRowMajor(camera.intrinsics.matrix())},
              {"depth_scale", camera.depth_scale}};
    if (camera.cam_from_world) {
      e["cam_R_w2c"] = json_fields::matrixToJsonRowMajor(camera.cam_from_world->rotation);
      e["cam_t_w2c"] = json_fields::vectorToJson(camera.cam_from_world->translation);
    }
    root[std::to_string(im_id)] = e;
  }
  json_fields::writeJsonAtomically(path, root);
}

void writeSceneGt(const fs::path& path, const SceneGt& gt) {
  json root = json::object();
  for (const auto& [im_id, instances] : gt) {
    json list = json::array();
    for (const GtInstance& inst : instances) {
      list.push_back({{"cam_R_m2c", json_fields::matrixToJsonRowMajor(inst.cam_from_model.rotation)},
                      {"cam_t_m2c", json_fields::vectorToJson(inst.cam_from_model.translation)},
                      {"obj_id", inst.obj_id}});
    }
    root[std::to_string(im_id)] = list;
  }
  json_fields::writeJsonAtomically(path, root);
}

void writeSceneGtInfo(const fs::path& path, const SceneGtInfo& all) {
  json root = json::object();
  for (const auto& [im_id, infos] : all) {
    json list = json::array();
    for (const GtInfo& info : infos) {
      list.push_back({{"bbox_obj", bboxToJson(info.bbox_obj)},
                      {"bbox_visib", bboxToJson(info.bbox_visib)},
                      {"px_count_all", info.px_count_all},
                      {"px_count_valid", info.px_count_valid},
                      {"px_count_visib", info.px_count_visib},
                      {"visib_fract", info.visib_fract}});
    }
    root[std::to_string(im_id)] = list;
  }
  json_fields::writeJsonAtomically(path, root);
}

std::vector<TestTarget> bop19Targets(int scene_id, const SceneGt& gt, const SceneGtInfo& info) {
  std::vector<TestTarget> targets;
  for (const auto& [im_id, instances] : gt) {
    const auto infos = info.find(im_id);
    std::map<int, int> counts;  // obj_id -> instances visible enough, in obj_id order
    for (size_t i = 0; i < instances.size(); ++i) {
      const bool visible = infos != info.end() && i < infos->second.size() && infos->second[i].visib_fract >= kBop19MinVisibleFraction;
      if (visible) ++counts[instances[i].obj_id];
    }
    for (const auto& [obj_id, count] : counts) targets.push_back({scene_id, im_id, obj_id, count});
  }
  return targets;
}

void writeTestTargets(const fs::path& path, const std::vector<TestTarget>& targets) {
  json list = json::array();
  for (const TestTarget& t : targets)
    list.push_back({{"im_id", t.im_id}, {"inst_count", t.inst_count}, {"obj_id", t.obj_id}, {"scene_id", t.scene_id}});
  json_fields::writeJsonAtomically(path, list);
}

void writeDatasetCamera(const fs::path& path, const DatasetCamera& camera) {
  const Intrinsics& k = camera.intrinsics;
  json root = {{"cx", k.cx},         {"cy", k.cy},         {"depth_scale", camera.depth_scale},
               {"fx", k.fx},         {"fy", k.fy},         {"height", k.height},
               {"width", k.width}};
  json_fields::writeJsonAtomically(path, root);
}

}  // namespace lchf::bop
