#include "test_support.h"

#include "lchf/train_object.h"

#include <unistd.h>

#include <atomic>
#include <fstream>

namespace lchf::test {
namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("lchf_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

fs::path lmoDataset() {
  const fs::path p = fs::path(LCHF_SHARED_DATA) / "lmo_scene2_rgb";
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : fs::path();
}

fs::path realRgbdDataset() {
  const fs::path p = fs::path(LCHF_SHARED_DATA) / "real_rgbd";
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : fs::path();
}

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

ObjectModel makeBox(float sx, float sy, float sz) {
  ObjectModel m;
  const float hx = sx / 2, hy = sy / 2, hz = sz / 2;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  }
  // Outward-facing (counter-clockwise seen from outside).
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

Rigid3d poseAt(const ObjectModel& model, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& centre) {
  return Rigid3d(rotation, centre - rotation * model.bboxCentre().cast<double>());
}

Eigen::Matrix3d awkwardRotation() {
  return (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(2.1, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

detector::Forest smallForest(const ObjectModel& model, int obj_id) {
  detector::TrainRequest request;
  request.obj_id = obj_id;
  request.training.viewpoints.level = 1;
  request.training.patch_stride_px = 12;
  request.forest.trees = 2;
  request.background_frames = 0;
  return detector::trainObjectForest(model, request);
}

detector::Forest annotationForest(const ObjectModel& model, int obj_id, const Intrinsics& camera) {
  detector::TrainRequest request;
  request.obj_id = obj_id;
  request.training.camera = camera;
  request.training.viewpoints.level = 1;
  request.training.patch_stride_px = 10;
  request.forest.trees = 4;
  request.background_frames = 8;
  return detector::trainObjectForest(model, request);
}

}  // namespace lchf::test
