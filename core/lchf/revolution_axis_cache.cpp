#include "lchf/revolution_axis_cache.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "lchf/pose_search_cache.h"
#include "util/atomic_file.h"

namespace lchf::detector {

namespace {

// Bump whenever bestRevolutionAxis or kRevolutionMinSurfaceFraction changes what it finds.
constexpr int kVersion = 1;

bool finiteVector(const nlohmann::json& j, Eigen::Vector3d* v) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return false;
    (*v)[i] = j[i].get<double>();
    if (!std::isfinite((*v)[i])) return false;
  }
  return true;
}

}  // namespace

std::filesystem::path revolutionAxisCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint) {
  return dir / "revolution-axis" / (fingerprintHex(mesh_fingerprint) + ".json");
}

void saveRevolutionAxis(const std::filesystem::path& path, const std::optional<RevolutionAxis>& axis, uint64_t mesh_fingerprint) {
  nlohmann::json j;
  j["version"] = kVersion;
  j["mesh"] = fingerprintHex(mesh_fingerprint);
  j["min_surface_fraction"] = kRevolutionMinSurfaceFraction;
  if (axis) {
    j["axis"] = {{"point", {axis->point.x(), axis->point.y(), axis->point.z()}},
                 {"direction", {axis->direction.x(), axis->direction.y(), axis->direction.z()}},
                 {"surface_fraction", axis->surface_fraction}};
  } else {
    j["axis"] = nullptr;
  }
  writeFileAtomically(path, j.dump(1) + "\n");
}

std::optional<CachedRevolutionAxis> loadRevolutionAxis(const std::filesystem::path& path, uint64_t mesh_fingerprint) {
  try {
    if (!std::filesystem::is_regular_file(path)) return std::nullopt;
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    if (j.value("version", 0) != kVersion || j.value("mesh", std::string()) != fingerprintHex(mesh_fingerprint) ||
        j.value("min_surface_fraction", -1.0) != kRevolutionMinSurfaceFraction || !j.contains("axis"))
      return std::nullopt;
    CachedRevolutionAxis cached;
    if (j["axis"].is_null()) return cached;
    RevolutionAxis axis;
    const nlohmann::json& a = j["axis"];
    if (!a.is_object() || !finiteVector(a.value("point", nlohmann::json()), &axis.point) ||
        !finiteVector(a.value("direction", nlohmann::json()), &axis.direction) || !a.contains("surface_fraction") ||
        !a["surface_fraction"].is_number())
      return std::nullopt;
    axis.surface_fraction = a["surface_fraction"].get<double>();
    if (std::abs(axis.direction.norm() - 1.0) > 1e-6 || !(axis.surface_fraction >= kRevolutionMinSurfaceFraction && axis.surface_fraction <= 1.0))
      return std::nullopt;
    cached.axis = axis;
    return cached;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace lchf::detector
