#include "dataset/dataset.h"

#include <algorithm>
#include <charconv>

#include "dataset/bop_json.h"
#include "dataset/images.h"
#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

bool isSixDigitName(const std::string& name, int* id) {
  if (name.size() != 6 || !std::all_of(name.begin(), name.end(), ::isdigit)) return false;
  std::from_chars(name.data(), name.data() + 6, *id);
  return true;
}

std::vector<int> listSceneIds(const fs::path& split_dir) {
  std::vector<int> ids;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(split_dir, ec)) {
    int id = 0;
    if (entry.is_directory() && isSixDigitName(entry.path().filename().string(), &id)) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

fs::path colourPathOf(const bop::SceneLayout& layout, int im_id) {
  std::error_code ec;
  if (fs::exists(layout.rgbPng(im_id), ec)) return layout.rgbPng(im_id);
  if (fs::exists(layout.rgbJpg(im_id), ec)) return layout.rgbJpg(im_id);
  if (fs::exists(layout.gray(im_id), ec)) return layout.gray(im_id);
  return layout.rgbPng(im_id);  // the error will name the expected file
}

}  // namespace

std::vector<int> Scene::imageIds() const {
  std::vector<int> ids;
  for (const auto& [im_id, camera] : cameras) ids.push_back(im_id);
  return ids;
}

std::shared_ptr<Dataset> Dataset::open(const fs::path& root, const std::string& split) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    throw DataError(ErrorKind::kMissingFile, root, "", "dataset folder not found");
  }
  std::shared_ptr<Dataset> dataset(new Dataset());
  dataset->root_ = root;
  for (const char* name : {"models", "models_eval", "models_cad"}) {
    if (fs::is_directory(root / name, ec)) {
      dataset->models_dir_ = root / name;
      break;
    }
  }
  if (dataset->models_dir_.empty()) {
    throw DataError(ErrorKind::kMissingFile, root / "models", "", "no models/ folder in the dataset");
  }
  dataset->models_info_ = bop::readModelsInfo(dataset->models_dir_ / "models_info.json");
  if (fs::exists(root / "camera.json", ec)) {
    dataset->dataset_camera_ = bop::readDatasetCamera(root / "camera.json");
  }
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    if (entry.is_directory() && !listSceneIds(entry.path()).empty()) {
      dataset->splits_.push_back(entry.path().filename().string());
    }
  }
  std::sort(dataset->splits_.begin(), dataset->splits_.end());
  if (!split.empty()) {
    if (std::find(dataset->splits_.begin(), dataset->splits_.end(), split) == dataset->splits_.end()) {
      throw DataError(ErrorKind::kMissingFile, root / split, "", "split folder not found or holds no scenes");
    }
    dataset->split_ = split;
  } else if (std::find(dataset->splits_.begin(), dataset->splits_.end(), "test") != dataset->splits_.end()) {
    dataset->split_ = "test";
  } else if (!dataset->splits_.empty()) {
    dataset->split_ = dataset->splits_.front();
  }
  if (!dataset->split_.empty()) dataset->scene_ids_ = listSceneIds(root / dataset->split_);
  return dataset;
}

std::vector<int> Dataset::objectIds() const {
  std::vector<int> ids;
  for (const auto& [id, info] : models_info_) ids.push_back(id);
  return ids;
}

std::shared_ptr<const ObjectModel> Dataset::model(int obj_id) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = models_.find(obj_id);
    if (it != models_.end()) return it->second;
  }
  // Load outside the lock: meshes take a while and other threads may want other models.
  auto model = std::make_shared<ObjectModel>(loadObjectModel(modelPath(obj_id), obj_id));
  std::lock_guard<std::mutex> lock(mutex_);
  return models_.emplace(obj_id, std::move(model)).first->second;
}

std::shared_ptr<const Scene> Dataset::scene(int scene_id) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = scenes_.find(scene_id);
    if (it != scenes_.end()) return it->second;
  }
  auto scene = std::make_shared<Scene>();
  scene->scene_id = scene_id;
  scene->layout.dir = root_ / split_ / bop::id6(scene_id);
  std::error_code ec;
  if (!fs::is_directory(scene->layout.dir, ec)) {
    throw DataError(ErrorKind::kMissingFile, scene->layout.dir, "", "scene folder not found");
  }
  scene->cameras = bop::readSceneCameras(scene->layout.sceneCamera());
  if (fs::exists(scene->layout.sceneGt(), ec)) scene->gt = bop::readSceneGt(scene->layout.sceneGt());
  if (fs::exists(scene->layout.sceneGtInfo(), ec)) {
    scene->gt_info = bop::readSceneGtInfo(scene->layout.sceneGtInfo());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  return scenes_.emplace(scene_id, std::move(scene)).first->second;
}

Frame Dataset::loadFrame(int scene_id, int im_id) const {
  const std::shared_ptr<const Scene> s = scene(scene_id);
  const auto camera_it = s->cameras.find(im_id);
  if (camera_it == s->cameras.end()) {
    throw DataError(ErrorKind::kMissingField, s->layout.sceneCamera(), "'" + std::to_string(im_id) + "'",
                    "no camera entry for this image");
  }
  Frame frame;
  frame.scene_id = scene_id;
  frame.im_id = im_id;
  frame.camera = camera_it->second;
  const fs::path colour_path = colourPathOf(s->layout, im_id);
  frame.colour = readColourImage(colour_path);
  if (dataset_camera_) {
    requireImageSize(colour_path, frame.colour, dataset_camera_->intrinsics.width,
                     dataset_camera_->intrinsics.height);
  }
  frame.camera.intrinsics.width = frame.colour.cols;
  frame.camera.intrinsics.height = frame.colour.rows;
  std::error_code ec;
  if (fs::exists(s->layout.depth(im_id), ec)) {
    frame.depth_mm = readDepthImage(s->layout.depth(im_id), frame.camera.depth_scale);
    requireImageSize(s->layout.depth(im_id), frame.depth_mm, frame.colour.cols, frame.colour.rows);
  }
  if (auto it = s->gt.find(im_id); it != s->gt.end()) frame.gt = it->second;
  if (auto it = s->gt_info.find(im_id); it != s->gt_info.end()) frame.gt_info = it->second;
  return frame;
}

std::vector<std::string> Dataset::validateImages(ProgressSink* progress, int per_scene) const {
  std::vector<std::string> problems;
  long total = 0, done = 0;
  std::vector<std::shared_ptr<const Scene>> scenes;
  for (int scene_id : scene_ids_) {
    try {
      scenes.push_back(scene(scene_id));
      total += static_cast<long>(scenes.back()->cameras.size());
    } catch (const DataError&) {
      // An unreadable scene is validate()'s problem.
    }
  }
  std::error_code ec;
  for (const auto& s : scenes) {
    int bad = 0;
    for (int im_id : s->imageIds()) {
      reportProgress(progress, "decoding images", done++, total);
      // Missing files are counted by validate(); here only what a present file holds.
      if (!fs::exists(colourPathOf(s->layout, im_id), ec)) continue;
      try {
        loadFrame(s->scene_id, im_id);
      } catch (const DataError& e) {
        if (++bad <= per_scene) problems.push_back(e.what());
      }
    }
    if (bad > per_scene) {
      problems.push_back(s->layout.dir.string() + ": " + std::to_string(bad - per_scene) + " more bad image(s)");
    }
  }
  reportProgress(progress, "decoding images", total, total);
  return problems;
}

std::vector<std::string> Dataset::validate() const {
  std::vector<std::string> problems;
  std::error_code ec;
  for (const auto& [obj_id, info] : models_info_) {
    if (!fs::exists(modelPath(obj_id), ec)) problems.push_back(modelPath(obj_id).string() + ": model file missing");
  }
  for (int scene_id : scene_ids_) {
    std::shared_ptr<const Scene> s;
    try {
      s = scene(scene_id);
    } catch (const DataError& e) {
      problems.push_back(e.what());
      continue;
    }
    long missing_colour = 0, missing_depth = 0;
    const bool has_depth_folder = fs::is_directory(s->layout.dir / "depth", ec);
    for (int im_id : s->imageIds()) {
      if (!fs::exists(colourPathOf(s->layout, im_id), ec)) ++missing_colour;
      if (has_depth_folder && !fs::exists(s->layout.depth(im_id), ec)) ++missing_depth;
    }
    const std::string where = s->layout.dir.string();
    if (missing_colour > 0) problems.push_back(where + ": " + std::to_string(missing_colour) + " image(s) listed in scene_camera.json have no colour file");
    if (missing_depth > 0) problems.push_back(where + ": " + std::to_string(missing_depth) + " image(s) have no depth file");
    for (const auto& [im_id, instances] : s->gt) {
      if (!s->cameras.count(im_id)) problems.push_back(where + ": scene_gt.json image " + std::to_string(im_id) + " has no camera entry");
      for (const GtInstance& inst : instances) {
        if (!models_info_.count(inst.obj_id)) {
          problems.push_back(where + ": scene_gt.json image " + std::to_string(im_id) + " names obj_id " +
                             std::to_string(inst.obj_id) + ", which models_info.json does not list");
        }
      }
      if (!s->gt_info.empty()) {
        auto info = s->gt_info.find(im_id);
        if (info == s->gt_info.end() || info->second.size() != instances.size()) {
          problems.push_back(where + ": scene_gt_info.json image " + std::to_string(im_id) +
                             " does not have one entry per ground-truth instance");
        }
      }
    }
  }
  return problems;
}

}  // namespace lchf
