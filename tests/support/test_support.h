#pragma once
// Helpers shared by the core tests: temporary folders, the shared real data, small meshes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "geometry/rigid3d.h"
#include "lchf/forest.h"
#include "model/object_model.h"
#include "util/error.h"

namespace lchf::test {

// A fresh folder under the system temp dir, removed when the object goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// ../shared/data/lmo_scene2_rgb, or empty when absent (tests then GTEST_SKIP).
std::filesystem::path lmoDataset();
// ../shared/data/real_rgbd (real Kinect, Xtion and RealSense frames), or empty when absent.
std::filesystem::path realRgbdDataset();

void writeText(const std::filesystem::path& path, const std::string& text);

// An axis-aligned box centred at the origin, 12 outward-facing triangles.
ObjectModel makeBox(float sx, float sy, float sz);

// cam_from_model placing the model's bounding-box centre at `centre` (camera frame) with `rotation`.
Rigid3d poseAt(const ObjectModel& model, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& centre);

// Upright in the image (the model's z up), tilted 30 degrees towards the camera, turned about
// its own axis by 17 degrees (the cup's handle on the right, a little towards the camera) and
// about the viewing ray by 29 degrees: a pose no table view shows exactly.
Eigen::Matrix3d awkwardRotation();

// A small forest of `model` (level-1 views, patches every 12 px, 2 trees, no background
// frames): seconds to train, enough to find a lone or paired object in a rendered frame.
detector::Forest smallForest(const ObjectModel& model, int obj_id);

// A forest as a user trains one for annotation work (4 trees from level-1 views, patches every
// 10 px, 8 background frames; about 3 s per object): what the proposal flows detect with.
detector::Forest annotationForest(const ObjectModel& model, int obj_id, const Intrinsics& camera);

}  // namespace lchf::test

// Expects `statement` to throw DataError of `expected_kind` whose message names `file_part`.
#define EXPECT_DATA_ERROR(statement, expected_kind, file_part)                            \
  do {                                                                                    \
    try {                                                                                 \
      statement;                                                                          \
      ADD_FAILURE() << "expected a DataError from: " #statement;                          \
    } catch (const ::lchf::DataError& e) {                                                \
      EXPECT_EQ(e.kind(), expected_kind) << e.what();                                     \
      EXPECT_NE(std::string(e.what()).find(file_part), std::string::npos) << e.what();    \
    }                                                                                     \
  } while (0)
