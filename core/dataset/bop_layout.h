#pragma once
// File names of the BOP layout, shared by the reader and the writer.
#include <cstdio>
#include <filesystem>
#include <string>

namespace lchf::bop {

inline std::string id6(int id) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%06d", id);
  return buffer;
}

struct SceneLayout {
  std::filesystem::path dir;  // <root>/<split>/<scene_id as 6 digits>

  std::filesystem::path sceneCamera() const { return dir / "scene_camera.json"; }
  std::filesystem::path sceneGt() const { return dir / "scene_gt.json"; }
  std::filesystem::path sceneGtInfo() const { return dir / "scene_gt_info.json"; }
  std::filesystem::path depth(int im_id) const { return dir / "depth" / (id6(im_id) + ".png"); }
  std::filesystem::path rgbPng(int im_id) const { return dir / "rgb" / (id6(im_id) + ".png"); }
  std::filesystem::path rgbJpg(int im_id) const { return dir / "rgb" / (id6(im_id) + ".jpg"); }
  std::filesystem::path gray(int im_id) const { return dir / "gray" / (id6(im_id) + ".tif"); }
  std::filesystem::path mask(int im_id, int gt_index) const {
    return dir / "mask" / (id6(im_id) + "_" + id6(gt_index) + ".png");
  }
  std::filesystem::path maskVisib(int im_id, int gt_index) const {
    return dir / "mask_visib" / (id6(im_id) + "_" + id6(gt_index) + ".png");
  }
};

inline std::filesystem::path modelFile(const std::filesystem::path& models_dir, int obj_id) {
  return models_dir / ("obj_" + id6(obj_id) + ".ply");
}

}  // namespace lchf::bop
