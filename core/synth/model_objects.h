#pragma once
// The objects of any BOP models/ folder (scanned meshes such as LINEMOD's, or a user's own) as
// objects the scene generator can place, like the bundled ones: `lchf synth --models DIR`.
#include <filesystem>
#include <vector>

#include "synth/bundled_objects.h"

namespace lchf::synth {

// The objects `obj_ids` of `models_dir` (all of models_info.json when empty), each with its
// mesh (vertex colours kept; a mesh without colours is drawn mid-grey) and its models_info
// entry. The mesh is re-centred nowhere: its model frame is the file's, as the ground truth
// must be. Throws DataError naming the file: a missing or unreadable models_info.json, an id
// it does not list, a mesh that loadObjectModel rejects (no faces, NaNs, truncated), or a
// mesh whose size says it is not in millimetres (diameter under 5 mm or over 5 m).
std::vector<BundledObject> loadModelObjects(const std::filesystem::path& models_dir, const std::vector<int>& obj_ids);

}  // namespace lchf::synth
