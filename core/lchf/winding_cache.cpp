#include "lchf/winding_cache.h"


#include <nlohmann/json.hpp>

#include "lchf/pose_search_cache.h"
#include "render/face_winding.h"
#include "util/atomic_file.h"

namespace lchf::detector {
namespace {

// Bump whenever checkWinding changes what it finds (its views, image size or tolerance).
constexpr int kVersion = 1;

const char* nameOf(ObjectModel::Winding w) {
  switch (w) {
    case ObjectModel::Winding::kOutward: return "outward";
    case ObjectModel::Winding::kInward: return "inward";
    case ObjectModel::Winding::kUnknown: break;
  }
  return "unknown";
}

}  // namespace

std::filesystem::path windingCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint) {
  return dir / "winding" / (fingerprintHex(mesh_fingerprint) + ".json");
}

void saveWinding(const std::filesystem::path& path, ObjectModel::Winding winding, uint64_t mesh_fingerprint, double max_changed) {
  nlohmann::json j;
  j["version"] = kVersion;
  j["mesh"] = fingerprintHex(mesh_fingerprint);
  j["max_changed"] = max_changed;
  j["winding"] = nameOf(winding);
  writeFileAtomically(path, j.dump(1) + "\n");
}

std::optional<ObjectModel::Winding> loadWinding(const std::filesystem::path& path, uint64_t mesh_fingerprint, double max_changed) {
  try {
    if (!std::filesystem::is_regular_file(path)) return std::nullopt;
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    if (!j.is_object() || j.value("version", 0) != kVersion || j.value("mesh", std::string()) != fingerprintHex(mesh_fingerprint) ||
        j.value("max_changed", -1.0) != max_changed)
      return std::nullopt;
    const std::string name = j.value("winding", std::string());
    for (ObjectModel::Winding w : {ObjectModel::Winding::kOutward, ObjectModel::Winding::kInward, ObjectModel::Winding::kUnknown}) {
      if (name == nameOf(w)) return w;
    }
    return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

ObjectModel::Winding measuredWinding(const ObjectModel& model, double max_changed) {
  const std::filesystem::path dir = poseSearchCacheDir();
  const uint64_t key = dir.empty() ? 0 : meshFingerprint(model);
  return loadOrBuildOnDisk<ObjectModel::Winding>(
      dir.empty() ? std::filesystem::path() : windingCacheFile(dir, key),
      [&](const std::filesystem::path& file) { return loadWinding(file, key, max_changed); },
      [&] { return checkWinding(model, max_changed).winding; },
      [&](const std::filesystem::path& file, ObjectModel::Winding w) { saveWinding(file, w, key, max_changed); });
}

}  // namespace lchf::detector
