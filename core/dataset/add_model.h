#pragma once
// Adding a new object's mesh to a dataset, so it can be annotated: any format assimp reads
// (PLY, OBJ, STL, glTF, ...), converted to BOP's binary PLY in millimetres as
// models/obj_<id>.ply, with its models_info.json entry (exact diameter, bounding box).
#include <filesystem>

#include "dataset/dataset.h"

namespace lchf {

struct AddModelOptions {
  int obj_id = 0;              // 0: one more than the largest id of the dataset
  double scale_to_mm = 1.0;    // e.g. 1000 for a mesh in metres
};

// Returns the new object's id. Throws DataError naming the file and the problem for a mesh
// that cannot be read (missing, truncated, empty, non-finite), an id already taken or a bad
// scale; nothing is written then. The PLY is written first and models_info.json last, each
// atomically, so a failure leaves the dataset as it was. Open the dataset again to see it.
int addModelToDataset(const Dataset& dataset, const std::filesystem::path& mesh_file, const AddModelOptions& options = {});

}  // namespace lchf
