// Regression tests for the malformed inputs that crashed, hung or were accepted silently (the
// robustness issue's sweep): each now gets a clear error naming the file.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "dataset/bop_json.h"
#include "lchf/forest_io.h"
#include "model/object_model.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

// A binary little-endian PLY: three vertices, then `faces` claimed in the header and the bytes
// of `face_bytes` as the face data.
void writeBinaryPly(const fs::path& path, const std::string& face_count, const std::string& face_bytes) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face " << face_count << "\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 10, 0, 0, 0, 10, 0};
  out.write(reinterpret_cast<const char*>(v), sizeof v);
  out << face_bytes;
}

std::string face(std::initializer_list<int> indices) {
  std::string bytes(1, static_cast<char>(indices.size()));
  for (int i : indices) bytes.append(reinterpret_cast<const char*>(&i), sizeof i);
  return bytes;
}

}  // namespace

TEST(BadInputRegression, PlyFaceCountsTheFileCannotHoldAreTruncationNotAHangOrAnAllocation) {
  test::TempDir dir;
  const fs::path ply = dir / "obj.ply";
  for (const char* count : {"4611686018427387904", "2147483648"}) {
    writeBinaryPly(ply, count, face({0, 1, 2}));
    EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  }
  // A list count whose bytes are past the end: truncated, not skipped.
  writeBinaryPly(ply, "2", face({0, 1, 2}));
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  // The same file with both faces present loads.
  writeBinaryPly(ply, "2", face({0, 1, 2}) + face({0, 2, 1}));
  EXPECT_EQ(loadObjectModel(ply).faces.size(), 2u);
}

TEST(BadInputRegression, AFaceIndexOutOfRangeIsRefusedBeforeTheTriangulation) {
  test::TempDir dir;
  const fs::path ply = dir / "obj.ply";
  writeBinaryPly(ply, "1", face({0, 1, 2, 100000}));
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
}

TEST(BadInputRegression, CameraMatricesBeyondAMillionPixelsAreRefused) {
  test::TempDir dir;
  const fs::path path = dir / "scene_camera.json";
  test::writeText(path, R"({"0": {"cam_K": [1e308, 0, 320, 0, 575, 240, 0, 0, 1], "depth_scale": 1.0}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(path), ErrorKind::kInvalidValue, "scene_camera.json");
  test::writeText(path, R"({"0": {"cam_K": [575, 0, 1e300, 0, 575, 240, 0, 0, 1], "depth_scale": 1.0}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(path), ErrorKind::kInvalidValue, "scene_camera.json");
  test::writeText(path, R"({"0": {"cam_K": [575, 0, 320, 0, 575, 240, 0, 0, 1], "depth_scale": 1e300}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(path), ErrorKind::kInvalidValue, "scene_camera.json");
  test::writeText(path, R"({"0": {"cam_K": [575, 0, 320, 0, 575, 240, 0, 0, 1], "depth_scale": 0.1}})");
  EXPECT_EQ(bop::readSceneCameras(path).size(), 1u);
}

TEST(BadInputRegression, AForestWithANonFiniteOrAbsurdDiameterIsRefused) {
  test::TempDir dir;
  const ObjectModel box = test::makeBox(60, 40, 30);
  detector::Forest forest = test::smallForest(box, 1);
  for (double diameter : {std::numeric_limits<double>::quiet_NaN(), -5.0, 1e300}) {
    forest.diameter_mm = diameter;
    detector::saveForest(dir / "bad.lchf", forest);  // a valid checksum over the bad value
    EXPECT_DATA_ERROR(detector::loadForest(dir / "bad.lchf"), ErrorKind::kUnreadable, "bad.lchf");
  }
}

TEST(BadInputRegression, InfoAndPreviewOnASceneWithoutImagesSayItAndDoNotCrash) {
  test::TempDir dir;
  synth::writeModelsFolder((dir / "models").string(), {synth::bundledObject(1)});
  test::writeText(dir / "test" / "000000" / "scene_camera.json", "{}");
  for (const std::string command : {"info", "preview"}) {
    const std::string line = std::string(LCHF_LCHF_BINARY) + " " + command + " " + dir.path().string() +
                             (command == "preview" ? " --out " + (dir / "p.png").string() : "") + " > " +
                             (dir / "out.txt").string() + " 2>&1";
    const int status = std::system(line.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << command << " was killed by a signal";
    if (command == "preview") {
      EXPECT_EQ(WEXITSTATUS(status), 2);  // nothing to show
    }
    std::ifstream in(dir / "out.txt");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("no images"), std::string::npos) << text;
  }
}

}  // namespace lchf
