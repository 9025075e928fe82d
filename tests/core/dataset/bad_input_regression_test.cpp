// Regression tests for the malformed inputs that crashed, hung or were accepted silently (the
// robustness issue's sweep): each now gets a clear error naming the file.
#include <gtest/gtest.h>

#include "annotation/project.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "dataset/bop_json.h"
#include "dataset/images.h"
#include "lchf/forest_io.h"
#include "model/object_model.h"
#include "recording/camera_calibration.h"
#include "util/atomic_file.h"
#include "synth/bundled_objects.h"
#include "synth/scene_generator.h"
#include "cli_runner.h"
#include "test_support.h"

#include <opencv2/imgcodecs.hpp>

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

// Found by the fuzz targets (tests/fuzz): a property line run into the element line before it
// ("element face 214749roperty list ...") was read as a face element without properties, and
// assimp spent more than 10 s on it.
TEST(BadInputRegression, AnElementLineWithTrailingTextOrNoPropertiesIsRefused) {
  test::TempDir dir;
  const auto ply = dir / "obj.ply";
  test::writeText(ply, "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 214749roperty list uchar int vertex_indices\nend_header\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  test::writeText(ply, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nend_header\n0 0 0\n1 0 0\n0 1 0\n\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
}

// Found by the fuzz targets: an ASCII entry with a word where a number belongs went to assimp,
// which misread it and leaked its buffers on the error path. Each entry must hold exactly the
// numbers its properties call for.
TEST(BadInputRegression, AsciiPlyEntriesMustHoldExactlyTheirNumbers) {
  test::TempDir dir;
  const auto ply = dir / "obj.ply";
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  test::writeText(ply, header + "0 0 0\n100 0 ader\n0 100 0\n3 0 1 2\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  test::writeText(ply, header + "0 0 0\n100 0 0\n0 100 0\n3 0 1\n");  // a list shorter than its length
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  test::writeText(ply, header + "0 0 0 7\n100 0 0\n0 100 0\n3 0 1 2\n");  // a value too many
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  test::writeText(ply, header + "0 0 0\n100 0 0\n0 100 0\n3 0 1 2\n");
  EXPECT_EQ(loadObjectModel(ply).faces.size(), 1u);
  // Found by the fuzz targets too: a .ply that does not start with "ply" went through assimp's
  // other importers, one of which hung on it.
  test::writeText(ply, "format binary_little_endian@@ _endian 1.ces\nend_hey\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  // And header lines no PLY has (an element named "verte|", a line "prortex_indices").
  test::writeText(ply, "ply\nformat ascii 1.0\nelement verte| 3\nproperty float x\nprortex_indices\nend_header\n0\n0\n0\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  test::writeText(ply, "ply\nformat ascii 1.0\nelement verte| 3\nproperty float x\nend_header\n0\n0\n0\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  // Found by the ply fuzz target (session 14): a second format line (text, then binary) and a
  // second vertex element; assimp leaked on it. The specification has one of each.
  const std::string found = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/ply/found_assimp_leak_two_formats.ply");
  test::writeText(ply, found);
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "format twice");
  test::writeText(ply, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 1\nproperty float y\n"
                       "end_header\n0\n0\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "element 'vertex' is declared twice");
  // And (session 14 too) a vertical tab between numbers and a line after the last entry: assimp
  // split the numbers differently, read on and leaked.
  const std::string tab = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/ply/found_assimp_leak_vertical_tab.ply");
  test::writeText(ply, tab);
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "control or non-ASCII character");
  test::writeText(ply, header + "0 0 0\n100 0 0\n0 100 0\n3 0 1 2\n3 1 2 0\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "goes on after the entries");
  // And a '+' sign on a face's corner count (with a vertex property named "0030...y"): assimp
  // misaligned its faces and its triangulation aborted the process (session 14).
  const std::string plus = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/ply/found_assimp_abort_plus_sign.ply");
  test::writeText(ply, plus);
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "no property y");
  test::writeText(ply, header + "0 0 0\n100 0 0\n0 100 0\n+3 0 1 2\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "a '+' sign");
  // And (session 15) a carriage return inside a vertex line: assimp ended the line there and
  // its triangulation aborted on the faces that followed. CRLF line ends stay readable.
  const std::string cr = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/ply/found_assimp_abort_lone_cr.ply");
  test::writeText(ply, cr);
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "carriage return that does not end a line");
  test::writeText(ply, header + "0 0 0\r\n100 0 0\r\n0 100 0\r\n3 0 1 2\r\n");
  EXPECT_EQ(loadObjectModel(ply).faces.size(), 1u);
  // end_header after a vertical tab on a property's line: assimp read on and looped.
  test::writeText(ply, header.substr(0, header.size() - 12 - 1) + "\vend_header\n0 0 0\n100 0 0\n0 100 0\n3 0 1 2\nend_header2 3\n");
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
}

// Found by the fuzz targets: binary faces with fewer than 3 corners or a corner past the
// vertices made assimp's post-processing abort the process (tests/fuzz/seeds/ply/
// found_face_corners.ply is the input it found).
TEST(BadInputRegression, BinaryFacesNeedThreeCornersAmongTheVertices) {
  test::TempDir dir;
  const auto ply = dir / "obj.ply";
  auto binaryPly = [&](std::vector<uint8_t> corners, int32_t last) {
    std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    text.append(reinterpret_cast<const char*>(v), sizeof v);
    text.push_back(static_cast<char>(corners.size()));
    for (size_t k = 0; k < corners.size(); ++k) {
      const int32_t index = k + 1 == corners.size() ? last : corners[k];
      text.append(reinterpret_cast<const char*>(&index), sizeof index);
    }
    test::writeText(ply, text);
  };
  binaryPly({0, 1}, 1);  // two corners
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  binaryPly({0, 1, 2}, 7);  // a corner past the 3 vertices
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  binaryPly({0, 1, 2}, -1);
  EXPECT_DATA_ERROR(loadObjectModel(ply), ErrorKind::kBadModel, "obj.ply");
  binaryPly({0, 1, 2}, 2);
  EXPECT_EQ(loadObjectModel(ply).faces.size(), 1u);
}

// Found by the fuzz targets: an integer field of 1e300 was cast to long (undefined behaviour,
// which clang's -fsanitize=float-cast-overflow reports and GCC's UBSan does not).
TEST(BadInputRegression, IntegersBeyondExactDoublesAreRefusedNotCast) {
  test::TempDir dir;
  test::writeText(dir / "scene_gt_info.json",
                  R"({"0": [{"bbox_obj": [1, 2, 3, 4], "bbox_visib": [1, 2, 3, 4], "px_count_all": 10,)"
                  R"( "px_count_valid": 9, "px_count_visib": 1e300, "visib_fract": 0.5}]})");
  EXPECT_DATA_ERROR(bop::readSceneGtInfo(dir / "scene_gt_info.json"), ErrorKind::kInvalidValue, "scene_gt_info.json");
  test::writeText(dir / "scene_gt.json",
                  R"({"0": [{"obj_id": 1e300, "cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 800]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "scene_gt.json"), ErrorKind::kInvalidValue, "scene_gt.json");
  test::writeText(dir / "project.json",
                  R"({"format": "lchf-annotation-project", "version": 1, "dataset_root": "x", "split": "test",)"
                  R"( "scene_id": 1e300, "reference_im_id": 0, "keypoints": [], "cameras": [], "instances": [], "notes": ""})");
  EXPECT_DATA_ERROR(annotation::loadProject(dir / "project.json"), ErrorKind::kInvalidValue, "project.json");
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

// Found by the recording fuzz target: a garbled ROS calibration on which OpenCV's YAML parser
// threw std::length_error (not cv::Exception), which escaped as "basic_string::_M_create".
TEST(BadInputRegression, AGarbledCalibrationYamlIsADataErrorNamingTheFile) {
  test::TempDir dir;
  const std::string seed = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/recording/found_length_error");
  test::writeText(dir / "garbled.yaml", seed.substr(1));  // the first byte picked the reader
  EXPECT_DATA_ERROR(recording::readCameraCalibration(dir / "garbled.yaml"), ErrorKind::kMalformedJson, "garbled.yaml");
}

}  // namespace lchf

namespace lchf {
namespace {

// Issue 21's sweep: a key given twice (nlohmann keeps the last silently) and one id written two
// ways ("0" and "000", which BOP's readers both take as 0) were accepted, the second entry
// overriding the first. Now each is refused, naming the file and the key.
TEST(BadInputRegression, AKeyGivenTwiceOrOneIdWrittenTwoWaysIsRefused) {
  test::TempDir dir;
  const std::string camera = R"({"cam_K": [500, 0, 320, 0, 500, 240, 0, 0, 1], "depth_scale": 0.1})";
  test::writeText(dir / "scene_camera.json", "{\"0\": " + camera + ", \"0\": " + camera + "}");
  EXPECT_DATA_ERROR(bop::readSceneCameras(dir / "scene_camera.json"), ErrorKind::kInvalidValue, "scene_camera.json");
  test::writeText(dir / "nested.json", "{\"0\": {\"cam_K\": [500, 0, 320, 0, 500, 240, 0, 0, 1], \"depth_scale\": 0.1, "
                                       "\"depth_scale\": 1e300}}");
  try {
    bop::readSceneCameras(dir / "nested.json");
    ADD_FAILURE() << "a duplicate depth_scale was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("'depth_scale'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos) << e.what();
  }
  // One id written two ways.
  test::writeText(dir / "scene_camera2.json", "{\"0\": " + camera + ", \"000\": " + camera + "}");
  EXPECT_DATA_ERROR(bop::readSceneCameras(dir / "scene_camera2.json"), ErrorKind::kInvalidValue, "appears twice (as '0' and '000')");
  const std::string info = R"({"diameter": 100.0, "min_x": -50, "min_y": -50, "min_z": -50, "size_x": 100, "size_y": 100, "size_z": 100})";
  test::writeText(dir / "models_info.json", "{\"1\": " + info + ", \"01\": " + info + "}");
  EXPECT_DATA_ERROR(bop::readModelsInfo(dir / "models_info.json"), ErrorKind::kInvalidValue, "appears twice (as '01' and '1')");
  // The same keys in different objects are fine.
  test::writeText(dir / "two.json", "{\"0\": " + camera + ", \"1\": " + camera + "}");
  EXPECT_EQ(bop::readSceneCameras(dir / "two.json").size(), 2u);
}

}  // namespace
}  // namespace lchf

namespace lchf {
namespace {

// Issue 21's sweep: `lchf info` said "problems: none" for truncated, 8-bit and colour depth
// images because it never decoded them. Now it decodes every image (--quick skips that).
TEST(BadInputRegression, InfoDecodesTheImagesAndNamesTheBadOnes) {
  test::TempDir dir;
  synth::SceneGeneratorOptions o;
  o.object_ids = {1};
  o.instances_per_object = 1;
  o.frames_per_scene = 3;
  synth::generateDataset(dir / "set", o);
  const std::filesystem::path depth = dir / "set" / "test" / "000000" / "depth";
  const std::string whole = readFile(depth / "000000.png");
  test::writeText(depth / "000000.png", whole.substr(0, whole.size() / 3));  // truncated
  cv::imwrite((depth / "000001.png").string(), cv::Mat(480, 640, CV_8U, cv::Scalar(90)));  // 8-bit depth
  std::string out;
  EXPECT_EQ(test::runLchf("info " + (dir / "set").string(), dir / "info.log", &out), 3) << out;
  EXPECT_NE(out.find("problems: 2"), std::string::npos) << out;
  EXPECT_NE(out.find("depth/000000.png"), std::string::npos) << out;
  EXPECT_NE(out.find("depth/000001.png"), std::string::npos) << out;
  EXPECT_EQ(out.find("depth/000002.png"), std::string::npos) << out;
  EXPECT_EQ(test::runLchf("info --quick " + (dir / "set").string(), dir / "quick.log", &out), 0) << out;
  EXPECT_NE(out.find("problems: none"), std::string::npos) << out;
}

}  // namespace
}  // namespace lchf

namespace lchf {
namespace {

// Found by the image fuzz target (session 14): bytes with DICOM's "DICM" mark where a DICOM
// file has it sent cv::imread to GDCM's reader, which aborted the process (an assertion). Only
// PNG, JPEG and TIFF files reach OpenCV now; anything else is a DataError naming the file.
TEST(BadInputRegression, AnImageThatIsNoPngJpegOrTiffIsRefusedBeforeOpenCvDecodesIt) {
  test::TempDir dir;
  const std::string found = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/image/found_gdcm_abort");
  test::writeText(dir / "colour.jpg", found.substr(1));  // the first byte picked the reader
  EXPECT_DATA_ERROR(readColourImage(dir / "colour.jpg"), ErrorKind::kBadImage, "not a PNG, JPEG or TIFF image");
  EXPECT_DATA_ERROR(readDepthImage(dir / "colour.jpg", 0.1), ErrorKind::kBadImage, "colour.jpg");
  test::writeText(dir / "bitmap.png", "BM" + std::string(100, '\0'));  // a BMP named .png
  EXPECT_DATA_ERROR(readMaskImage(dir / "bitmap.png"), ErrorKind::kBadImage, "not a PNG, JPEG or TIFF image");
  // The formats BOP uses still read.
  const cv::Mat grey(4, 4, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::imwrite((dir / "a.png").string(), grey);
  cv::imwrite((dir / "a.jpg").string(), grey);
  cv::imwrite((dir / "a.tif").string(), grey);
  for (const char* name : {"a.png", "a.jpg", "a.tif"}) EXPECT_EQ(readColourImage(dir / name).cols, 4) << name;
}

}  // namespace
}  // namespace lchf

namespace lchf {
namespace {

// Found by the bop_json fuzz target (session 14): a bbox value of -1.1e100 in
// scene_gt_info.json was cast to int (undefined behaviour, caught by UBSan's float-cast-overflow
// check). Now the range is checked first.
TEST(BadInputRegression, ABboxValueBeyondIntIsRefusedBeforeItIsCast) {
  test::TempDir dir;
  const std::string found = readFile(std::filesystem::path(LCHF_SOURCE_DIR) / "tests/fuzz/seeds/bop_json/found_bbox_beyond_int");
  test::writeText(dir / "scene_gt_info.json", found.substr(1));  // the first byte picked the reader
  EXPECT_DATA_ERROR(bop::readSceneGtInfo(dir / "scene_gt_info.json"), ErrorKind::kInvalidValue, "within +-1e9 pixels");
}

}  // namespace
}  // namespace lchf
