#pragma once
// The revolution axis of a mesh (lchf/near_symmetry.h, revolutionAxisFor) on disk, beside the
// pose-search tables (lchf/pose_search_cache.h: the same folder rules): finding it fits axes
// over 642 directions, which takes seconds for a scanned mesh, and every `lchf detect` run paid
// it again for every object (docs/performance.md). Keyed by the mesh's content; a file that is
// missing, corrupt, of another version or another mesh is ignored (the axis is found again and
// saved).
#include <filesystem>
#include <optional>

#include "lchf/near_symmetry.h"

namespace lchf::detector {

// What revolutionAxisFor found for a mesh: an axis, or that it has none.
struct CachedRevolutionAxis {
  std::optional<RevolutionAxis> axis;
};

std::filesystem::path revolutionAxisCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint);

// JSON, written atomically; throws DataError (kWriteFailed) naming the file.
void saveRevolutionAxis(const std::filesystem::path& path, const std::optional<RevolutionAxis>& axis, uint64_t mesh_fingerprint);

// std::nullopt (never an exception) when the file is absent or not a valid entry for this mesh.
std::optional<CachedRevolutionAxis> loadRevolutionAxis(const std::filesystem::path& path, uint64_t mesh_fingerprint);

}  // namespace lchf::detector
