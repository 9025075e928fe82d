#include "dataset/add_model.h"

#include <cmath>
#include <system_error>

#include "dataset/bop_json.h"
#include "util/error.h"

namespace lchf {

int addModelToDataset(const Dataset& dataset, const std::filesystem::path& mesh_file, const AddModelOptions& options) {
  if (!(options.scale_to_mm > 0.0) || !std::isfinite(options.scale_to_mm)) {
    throw DataError(ErrorKind::kInvalidValue, mesh_file, "scale", "the scale to millimetres must be a positive number");
  }
  ModelsInfo info = dataset.modelsInfo();
  const int obj_id = options.obj_id > 0 ? options.obj_id : (info.empty() ? 1 : info.rbegin()->first + 1);
  if (info.contains(obj_id)) {
    throw DataError(ErrorKind::kInvalidValue, dataset.modelsDir() / "models_info.json", std::to_string(obj_id),
                    "object id " + std::to_string(obj_id) + " is already in the dataset");
  }
  ObjectModel model = loadObjectModel(mesh_file, obj_id);  // DataError for unreadable meshes
  if (options.scale_to_mm != 1.0) {
    for (auto& v : model.vertices) v *= static_cast<float>(options.scale_to_mm);
  }
  model.computeNormalsIfMissing();
  ModelInfo entry;
  entry.diameter = model.diameter();
  entry.min = model.bboxMin().cast<double>();
  entry.size = model.bboxSize().cast<double>();
  if (!(entry.diameter > 0.0)) {
    throw DataError(ErrorKind::kBadModel, mesh_file, "", "the mesh has no extent (all vertices coincide)");
  }
  info[obj_id] = entry;
  const std::filesystem::path ply = bop::modelFile(dataset.modelsDir(), obj_id);
  saveObjectModelPly(ply, model);
  try {
    bop::writeModelsInfo(dataset.modelsDir() / "models_info.json", info);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(ply, ec);  // no half-added object
    throw;
  }
  return obj_id;
}

}  // namespace lchf
