#include "synth/model_objects.h"

#include <cmath>
#include <cstdio>

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "util/error.h"

namespace lchf::synth {
namespace fs = std::filesystem;

std::vector<BundledObject> loadModelObjects(const fs::path& models_dir, const std::vector<int>& obj_ids) {
  const fs::path info_path = models_dir / "models_info.json";
  const ModelsInfo infos = bop::readModelsInfo(info_path);
  std::vector<int> ids = obj_ids;
  if (ids.empty()) {
    for (const auto& [id, info] : infos) ids.push_back(id);
  }
  std::vector<BundledObject> objects;
  for (int id : ids) {
    const auto it = infos.find(id);
    if (it == infos.end()) {
      throw DataError(ErrorKind::kInvalidValue, info_path, std::to_string(id), "no such object in models_info.json");
    }
    const fs::path mesh_path = bop::modelFile(models_dir, id);
    ObjectModel model = loadObjectModel(mesh_path, id);
    const double diameter = pointSetDiameter(model.vertices);
    if (!(diameter >= 5.0 && diameter <= 5000.0)) {
      char problem[160];
      std::snprintf(problem, sizeof problem,
                    "the mesh is %.4g units across; models must be in millimetres (a mesh in metres needs x1000: "
                    "lchf-studio's Add Object Model converts)", diameter);
      throw DataError(ErrorKind::kBadModel, mesh_path, "", problem);
    }
    if (model.colours.empty()) model.colours.assign(model.vertices.size(), {128, 128, 128});
    model.computeNormalsIfMissing();
    char name[32];
    std::snprintf(name, sizeof name, "obj_%06d", id);
    objects.push_back({id, name, std::move(model), it->second});
  }
  return objects;
}

}  // namespace lchf::synth
