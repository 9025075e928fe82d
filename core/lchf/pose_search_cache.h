#pragma once
// The pose search's tables on disk: built once per mesh (keyed by its content), not once per
// process. Building one renders 642 views of the mesh, which takes seconds for a scanned LINEMOD
// mesh, and every `lchf detect` run and every studio session did it again for every object
// (docs/performance.md).
// Folder: $LCHF_CACHE_DIR, else $XDG_CACHE_HOME/lchf, else $HOME/.cache/lchf (empty when none
// is set: no disk cache). A file that is missing, truncated, corrupt or of another version or
// mesh is ignored and the table built again; a folder that cannot be written costs only that.
#include <filesystem>
#include <string>
#include <exception>
#include <optional>

#include "lchf/pose_search.h"

namespace lchf::detector {

std::filesystem::path poseSearchCacheDir();

// A mesh's fingerprint as the caches write it, 16 hex digits: their file names and the "mesh" of
// their entries.
std::string fingerprintHex(uint64_t mesh_fingerprint);

// The disk step of the per-mesh caches (the pose-search tables, lchf/revolution_axis_cache.h):
// what `load` reads from `file` when it is valid, else what `build` makes, saved by `save` for
// the next process (an empty `file`: no disk cache; a cache that cannot be written costs only
// that).
template <class T, class Load, class Build, class Save>
T loadOrBuildOnDisk(const std::filesystem::path& file, Load&& load, Build&& build, Save&& save) {
  if (!file.empty()) {
    if (std::optional<T> cached = load(file)) return std::move(*cached);
  }
  T built = build();
  if (!file.empty()) {
    try {
      save(file, built);
    } catch (const std::exception&) {
    }
  }
  return built;
}

// The file of a mesh's table in `dir`.
std::filesystem::path poseSearchCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint);

// Binary, little-endian, with a format version, the mesh's fingerprint, the table options it
// was built with and a checksum. Writes atomically; throws DataError (kWriteFailed) naming the file.
void savePoseSearchTable(const std::filesystem::path& path, const PoseSearchTable& table, uint64_t mesh_fingerprint);

// std::nullopt (never an exception) when the file is absent or is not a valid table of this
// mesh built with today's defaults.
std::optional<PoseSearchTable> loadPoseSearchTable(const std::filesystem::path& path, uint64_t mesh_fingerprint);

}  // namespace lchf::detector
