#pragma once
// Reading and writing the JSON files of a BOP dataset. Readers validate every field and throw
// DataError naming the file, the entry and the problem; writers are atomic.
#include <filesystem>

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

}  // namespace lchf::bop
