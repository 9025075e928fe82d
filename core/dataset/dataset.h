#pragma once
// A BOP dataset on disk, opened lazily: opening reads models_info.json and lists the scenes;
// a scene's JSON files are read when the scene is first asked for, and images only when a
// frame is loaded. Thread-safe: the studio loads frames off the GUI thread.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "dataset/bop_layout.h"
#include "dataset/bop_types.h"
#include "model/object_model.h"
#include "util/progress.h"

namespace lchf {

struct Scene {
  int scene_id = 0;
  bop::SceneLayout layout;
  SceneCameras cameras;  // scene_camera.json (required)
  SceneGt gt;            // scene_gt.json (optional: empty when absent)
  SceneGtInfo gt_info;   // scene_gt_info.json (optional)

  std::vector<int> imageIds() const;
  bool hasGt() const { return !gt.empty(); }
};

struct Frame {
  int scene_id = 0;
  int im_id = 0;
  SceneCamera camera;                // intrinsics carry the image size
  cv::Mat colour;                    // CV_8UC3 BGR
  cv::Mat depth_mm;                  // CV_32F millimetres, 0 = no measurement; empty if none
  std::vector<GtInstance> gt;        // may be empty
  std::vector<GtInfo> gt_info;       // empty or one per gt instance

  bool hasDepth() const { return !depth_mm.empty(); }
};

class Dataset {
 public:
  // `root` holds models/ (or models_eval/) and one or more split folders (test/, train_pbr/, ...).
  // `split` empty picks "test" when present, else the first split folder found.
  // Throws DataError when the root, the models folder or models_info.json is missing or bad.
  static std::shared_ptr<Dataset> open(const std::filesystem::path& root, const std::string& split = "");

  const std::filesystem::path& root() const { return root_; }
  const std::string& split() const { return split_; }
  std::vector<std::string> splits() const { return splits_; }
  const std::filesystem::path& modelsDir() const { return models_dir_; }
  const ModelsInfo& modelsInfo() const { return models_info_; }
  std::vector<int> objectIds() const;
  const std::optional<DatasetCamera>& datasetCamera() const { return dataset_camera_; }

  std::filesystem::path modelPath(int obj_id) const { return bop::modelFile(models_dir_, obj_id); }
  // Loaded on first use and cached.
  std::shared_ptr<const ObjectModel> model(int obj_id) const;

  std::vector<int> sceneIds() const { return scene_ids_; }
  std::shared_ptr<const Scene> scene(int scene_id) const;
  Frame loadFrame(int scene_id, int im_id) const;

  // Everything wrong with the dataset that can be found without decoding every image:
  // unreadable JSON, missing images, unknown object ids, missing model files, count mismatches.
  std::vector<std::string> validate() const;
  // Every frame's colour and depth image decoded, as the tools would load it: truncated or
  // corrupt files, 8-bit or colour depth images, sizes that disagree with the colour image or
  // camera.json. One line per bad image (the file and the problem), at most `per_scene` per
  // scene and then a count of the rest. Files missing altogether are validate()'s.
  std::vector<std::string> validateImages(ProgressSink* progress = nullptr, int per_scene = 10) const;

 private:
  Dataset() = default;

  std::filesystem::path root_;
  std::string split_;
  std::vector<std::string> splits_;
  std::filesystem::path models_dir_;
  ModelsInfo models_info_;
  std::optional<DatasetCamera> dataset_camera_;
  std::vector<int> scene_ids_;

  mutable std::mutex mutex_;
  mutable std::map<int, std::shared_ptr<const Scene>> scenes_;
  mutable std::map<int, std::shared_ptr<const ObjectModel>> models_;
};

}  // namespace lchf
