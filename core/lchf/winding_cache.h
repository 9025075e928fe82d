#pragma once
// The measured winding of a detector's render mesh (render/face_winding.h) on disk, beside the
// pose-search tables (lchf/pose_search_cache.h: the same folder rules): measuring it renders the
// mesh 84 times (10-25 ms per clustered LINEMOD mesh, 0.27 s of CPU for the 8 objects of every
// `lchf detect`), and the answer depends only on the mesh. Keyed by the render mesh's content
// and the criterion (checkWinding's max_changed); a file that is missing, corrupt, of another
// version, another mesh or another criterion is ignored (the winding is measured again and
// saved).
#include <filesystem>
#include <optional>

#include "model/object_model.h"

namespace lchf::detector {

std::filesystem::path windingCacheFile(const std::filesystem::path& dir, uint64_t mesh_fingerprint);

// JSON, written atomically; throws DataError (kWriteFailed) naming the file.
void saveWinding(const std::filesystem::path& path, ObjectModel::Winding winding, uint64_t mesh_fingerprint, double max_changed);

// std::nullopt (never an exception) when the file is absent or not a valid entry for this mesh
// and criterion.
std::optional<ObjectModel::Winding> loadWinding(const std::filesystem::path& path, uint64_t mesh_fingerprint, double max_changed);

// checkWinding(model, max_changed).winding, from the disk cache when it holds it (else measured
// and saved there).
ObjectModel::Winding measuredWinding(const ObjectModel& model, double max_changed = 0.005);

}  // namespace lchf::detector
