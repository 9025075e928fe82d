#include "dataset/dataset.h"

#include <gtest/gtest.h>

#include "dataset/bop_json.h"
#include "dataset/images.h"
#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

const Intrinsics kCamera{500.0, 500.0, 159.5, 119.5, 320, 240};

// A one-scene, two-frame dataset of a rendered box: enough to exercise every file the reader
// touches.
void writeTinyDataset(const fs::path& root) {
  ObjectModel box = test::makeBox(80, 60, 40);
  box.computeNormalsIfMissing();
  saveObjectModelPly(root / "models/obj_000003.ply", box);
  ModelsInfo info;
  info[3] = {box.diameter(), box.bboxMin().cast<double>(), box.bboxSize().cast<double>(), {}, {}};
  bop::writeModelsInfo(root / "models/models_info.json", info);
  bop::writeDatasetCamera(root / "camera.json", {kCamera, 0.1});
  const bop::SceneLayout layout{root / "test" / "000005"};
  SceneCameras cameras;
  SceneGt gt;
  for (int im_id : {0, 4}) {
    const Rigid3d cam_from_model(Eigen::AngleAxisd(0.3 * im_id, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                                 {0, 0, 700.0 + 50 * im_id});
    RenderOptions options;
    options.want_colour = true;
    const RenderResult r = render(kCamera, {{&box, cam_from_model}}, options);
    writeColourImage(layout.rgbPng(im_id), r.colour);
    writeDepthImage(layout.depth(im_id), r.depth_mm, 0.1);
    cameras[im_id] = {Intrinsics::fromMatrix(kCamera.matrix(), 0, 0), 0.1, std::nullopt};
    gt[im_id] = {{3, cam_from_model}};
  }
  bop::writeSceneCameras(layout.sceneCamera(), cameras);
  bop::writeSceneGt(layout.sceneGt(), gt);
}

}  // namespace

TEST(Dataset, OpensLazilyAndLoadsFrames) {
  test::TempDir dir;
  writeTinyDataset(dir.path());
  const auto dataset = Dataset::open(dir.path());
  EXPECT_EQ(dataset->split(), "test");
  EXPECT_EQ(dataset->sceneIds(), std::vector<int>{5});
  EXPECT_EQ(dataset->objectIds(), std::vector<int>{3});
  EXPECT_TRUE(dataset->validate().empty());
  const auto scene = dataset->scene(5);
  EXPECT_EQ(scene->imageIds(), (std::vector<int>{0, 4}));
  const Frame frame = dataset->loadFrame(5, 4);
  EXPECT_EQ(frame.colour.type(), CV_8UC3);
  ASSERT_TRUE(frame.hasDepth());
  EXPECT_EQ(frame.camera.intrinsics.width, 320);
  ASSERT_EQ(frame.gt.size(), 1u);
  // Depth went through uint16 at 0.1 mm per unit: 0.05 mm quantisation error at most.
  const RenderResult r = render(kCamera, {{dataset->model(3).get(), frame.gt[0].cam_from_model}});
  EXPECT_NEAR(frame.depth_mm.at<float>(120, 160), r.depth_mm.at<float>(120, 160), 0.051);
  EXPECT_EQ(dataset->model(3)->faces.size(), 12u);
  EXPECT_EQ(dataset->model(3).get(), dataset->model(3).get());  // cached
}

TEST(Dataset, ValidateFindsProblems) {
  test::TempDir dir;
  writeTinyDataset(dir.path());
  fs::remove(dir / "test/000005/rgb/000004.png");
  SceneGt gt = bop::readSceneGt(dir / "test/000005/scene_gt.json");
  gt[0].push_back({99, Rigid3d()});
  bop::writeSceneGt(dir / "test/000005/scene_gt.json", gt);
  const auto problems = Dataset::open(dir.path())->validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("no colour file"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("obj_id 99"), std::string::npos) << problems[1];
  EXPECT_DATA_ERROR(Dataset::open(dir.path())->loadFrame(5, 4), ErrorKind::kMissingFile, "000004.png");
}

TEST(Dataset, BadDatasetsGiveClearErrors) {
  test::TempDir dir;
  EXPECT_DATA_ERROR(Dataset::open(dir / "nope"), ErrorKind::kMissingFile, "nope");
  EXPECT_DATA_ERROR(Dataset::open(dir.path()), ErrorKind::kMissingFile, "models");
  writeTinyDataset(dir.path());
  EXPECT_DATA_ERROR(Dataset::open(dir.path(), "train"), ErrorKind::kMissingFile, "train");
  // Depth of the wrong size.
  writeDepthImage(dir / "test/000005/depth/000000.png", cv::Mat(10, 10, CV_32F, cv::Scalar(5)), 0.1);
  EXPECT_DATA_ERROR(Dataset::open(dir.path())->loadFrame(5, 0), ErrorKind::kBadImage, "expected 320x240");
  EXPECT_DATA_ERROR(Dataset::open(dir.path())->loadFrame(5, 3), ErrorKind::kMissingField, "'3'");
  // Corrupt scene JSON surfaces when the scene is opened, and in validate().
  test::writeText(dir / "test/000005/scene_camera.json", "{");
  EXPECT_DATA_ERROR(Dataset::open(dir.path())->scene(5), ErrorKind::kMalformedJson, "scene_camera.json");
  EXPECT_EQ(Dataset::open(dir.path())->validate().size(), 1u);
  test::writeText(dir / "models/models_info.json", R"({"3": {"diameter": "big"}})");
  EXPECT_DATA_ERROR(Dataset::open(dir.path()), ErrorKind::kWrongType, "'3'.diameter");
}

}  // namespace lchf
