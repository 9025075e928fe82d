#pragma once
// Reading and writing the JSON files of a BOP dataset. Readers validate every field and throw
// DataError naming the file, the entry and the problem; writers are atomic.
#include <filesystem>
#include <vector>

#include "dataset/bop_types.h"

namespace lchf::bop {

ModelsInfo readModelsInfo(const std::filesystem::path& path);
SceneCameras readSceneCameras(const std::filesystem::path& path);
SceneGt readSceneGt(const std::filesystem::path& path);
SceneGtInfo readSceneGtInfo(const std::filesystem::path& path);
DatasetCamera readDatasetCamera(const std::filesystem::path& path);

void writeModelsInfo(const std::filesystem::path& path, const ModelsInfo& info);
void writeSceneCameras(const std::filesystem::path& path, const SceneCameras& cameras);
void writeSceneGt(const std::filesystem::path& path, const SceneGt& gt);
void writeSceneGtInfo(const std::filesystem::path& path, const SceneGtInfo& info);
void writeDatasetCamera(const std::filesystem::path& path, const DatasetCamera& camera);

// test_targets_bop19.json, the list the BOP toolkit's evaluation reads: per scene, image and
// object, the number of its instances at least kBop19MinVisibleFraction visible (the BOP 19
// rule). Objects with no such instance in an image are not targets there.
inline constexpr double kBop19MinVisibleFraction = 0.1;
struct TestTarget {
  int scene_id = 0, im_id = 0, obj_id = 0, inst_count = 0;
};
std::vector<TestTarget> bop19Targets(int scene_id, const SceneGt& gt, const SceneGtInfo& info);
void writeTestTargets(const std::filesystem::path& path, const std::vector<TestTarget>& targets);

}  // namespace lchf::bop
