// The generator with a user's own meshes (a BOP models/ folder) and with real RGB-D frames as
// backgrounds. The tests on the LINEMOD meshes and the real frames of ../shared/data/real_rgbd
// skip when that folder is absent; the others use the bundled models folder and made-up frames.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "dataset/bop_json.h"
#include "dataset/dataset.h"
#include "dataset/images.h"
#include "geometry/plane_fit.h"
#include "render/visibility.h"
#include "synth/bundled_objects.h"
#include "synth/model_objects.h"
#include "synth/real_background.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::synth {
namespace fs = std::filesystem;

namespace {

fs::path bundledModelsFolder() { return fs::path(LCHF_SOURCE_DIR) / "resources" / "models"; }

// Every GT pose of every frame, rendered again against the stored depth, gives the stored masks
// and statistics. Returns the number of instances checked.
int expectMasksMatchGt(const Dataset& dataset) {
  int checked = 0;
  for (int scene_id : dataset.sceneIds()) {
    const auto scene = dataset.scene(scene_id);
    for (int im_id : scene->imageIds()) {
      const Frame frame = dataset.loadFrame(scene_id, im_id);
      EXPECT_TRUE(frame.hasDepth());
      EXPECT_EQ(frame.gt_info.size(), frame.gt.size());
      std::vector<PosedModel> posed;
      for (const GtInstance& g : frame.gt) posed.push_back({dataset.model(g.obj_id), g.cam_from_model});
      const auto visibility = computeVisibility(frame.camera.intrinsics, frame.depth_mm, posed);
      for (size_t i = 0; i < posed.size(); ++i) {
        const cv::Mat mask = readMaskImage(scene->layout.mask(im_id, static_cast<int>(i)));
        const cv::Mat visib = readMaskImage(scene->layout.maskVisib(im_id, static_cast<int>(i)));
        EXPECT_EQ(cv::countNonZero(mask != visibility[i].mask), 0) << scene_id << "/" << im_id << " #" << i;
        // The stored depth went through 0.1 mm quantisation: a handful of boundary pixels.
        EXPECT_LE(cv::countNonZero(visib != visibility[i].mask_visib), 5) << scene_id << "/" << im_id << " #" << i;
        EXPECT_EQ(frame.gt_info[i].px_count_all, visibility[i].info.px_count_all);
        EXPECT_EQ(frame.gt_info[i].bbox_obj, visibility[i].info.bbox_obj);
        ++checked;
      }
    }
  }
  return checked;
}

}  // namespace

TEST(ModelObjects, LoadsTheChosenObjectsOfABopModelsFolder) {
  const auto objects = loadModelObjects(bundledModelsFolder(), {3, 4});
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].obj_id, 3);
  EXPECT_EQ(objects[1].obj_id, 4);
  EXPECT_EQ(objects[0].model.colours.size(), objects[0].model.vertices.size());
  EXPECT_NEAR(objects[0].info.diameter, bundledObject(3).info.diameter, 1e-3);
  EXPECT_EQ(loadModelObjects(bundledModelsFolder(), {}).size(), bundledObjects().size());  // all of them
}

TEST(ModelObjects, BadFoldersAndMeshesAreNamed) {
  EXPECT_DATA_ERROR(loadModelObjects(bundledModelsFolder(), {42}), ErrorKind::kInvalidValue, "models_info.json");
  test::TempDir dir;
  EXPECT_DATA_ERROR(loadModelObjects(dir.path(), {1}), ErrorKind::kMissingFile, "models_info.json");
  // A box 0.1 units across: a mesh in metres.
  const fs::path models = dir / "models";
  fs::create_directories(models);
  const ObjectModel box = test::makeBox(0.1f, 0.1f, 0.1f);
  saveObjectModelPly(models / "obj_000001.ply", box);
  ModelsInfo infos;
  infos[1].diameter = 0.17;
  infos[1].size = Eigen::Vector3d(0.1, 0.1, 0.1);
  bop::writeModelsInfo(models / "models_info.json", infos);
  EXPECT_DATA_ERROR(loadModelObjects(models, {1}), ErrorKind::kBadModel, "obj_000001.ply");
  // A truncated mesh file.
  test::writeText(models / "obj_000001.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  EXPECT_THROW(loadModelObjects(models, {1}), DataError);
}

TEST(ModelObjects, TheGeneratorPlacesThemAtAnyRotationWithMasksMatchingTheGt) {
  test::TempDir dir;
  SceneGeneratorOptions options;
  options.models_dir = bundledModelsFolder();
  options.object_ids = {3, 4};
  options.any_rotation = true;
  options.frames_per_scene = 2;
  options.instances_per_object = 2;
  options.seed = 5;
  const auto summary = generateDataset(dir.path(), options);
  EXPECT_EQ(summary.instances, 2 * 4);
  const auto dataset = Dataset::open(dir.path());
  EXPECT_TRUE(dataset->validate().empty());
  EXPECT_EQ(dataset->objectIds(), (std::vector<int>{3, 4}));
  EXPECT_EQ(expectMasksMatchGt(*dataset), 8);
  // At any rotation: the objects' up axes point every which way, not only along the three
  // resting directions of a table scene.
  const Frame frame = dataset->loadFrame(0, 0);
  const Rigid3d world_from_cam = frame.camera.cam_from_world->inverse();
  int off_axis = 0;
  for (const GtInstance& g : frame.gt) {
    const Eigen::Vector3d up = (world_from_cam * g.cam_from_model).rotation.col(2);
    off_axis += std::abs(up.z()) < 0.95 && std::abs(up.z()) > 0.05;
  }
  EXPECT_GE(off_axis, 2);
}

TEST(ModelObjects, LinemodMeshesGiveADatasetWhoseMasksMatchTheGt) {
  const fs::path real = test::realRgbdDataset();
  if (real.empty()) GTEST_SKIP() << "needs ../shared/data/real_rgbd (the LINEMOD meshes), which is absent";
  test::TempDir dir;
  SceneGeneratorOptions options;
  options.models_dir = real / "models";
  options.object_ids = {5, 9};
  options.container = Container::kBin;
  options.any_rotation = true;
  options.frames_per_scene = 2;
  options.instances_per_object = 3;
  generateDataset(dir.path(), options);
  const auto dataset = Dataset::open(dir.path());
  EXPECT_TRUE(dataset->validate().empty());
  EXPECT_EQ(expectMasksMatchGt(*dataset), 2 * 6);
  // The meshes are the LINEMOD ones, model frame and all.
  EXPECT_NEAR(dataset->modelsInfo().at(5).diameter, 201.404, 0.01);
  EXPECT_EQ(dataset->model(9)->vertices.size(), loadObjectModel(real / "models" / "obj_000009.ply").vertices.size());
}

TEST(SupportPlane, FindsATiltedTableAndWhereItIsSeen) {
  const Intrinsics k{575, 575, 319.5, 239.5, 640, 480};
  // A table 800 mm below and in front of the camera, tilted 40 degrees, seen in the whole image.
  const Eigen::Vector3d normal = Eigen::Vector3d(0, -std::cos(40 * M_PI / 180), -std::sin(40 * M_PI / 180));
  const double offset = 600.0;  // normal . p + offset = 0
  cv::Mat depth(480, 640, CV_32F, cv::Scalar(0));
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double z = -offset / normal.dot(ray);
      if (z > 0 && z < 5000) depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  const auto support = findSupportPlane(depth, k);
  ASSERT_TRUE(support.has_value());
  EXPECT_NEAR(support->cam_from_support.rotation.col(2).dot(normal), 1.0, 1e-4);  // towards the camera
  EXPECT_NEAR((support->cam_from_support.inverse().translation).z(), offset, 0.5);  // camera height
  EXPECT_LT(support->area_min.x(), -100);
  EXPECT_GT(support->area_max.x(), 100);
  // No plane in noise-free clutter of three depths at random: nothing to stand on.
  cv::Mat clutter(480, 640, CV_32F);
  cv::randu(clutter, cv::Scalar(300), cv::Scalar(3000));
  EXPECT_FALSE(findSupportPlane(clutter, k).has_value());
}

TEST(Composite, KeepsTheRealDepthWhereTheRealSurfaceIsInFront) {
  const cv::Size size(8, 4);
  cv::Mat real_colour(size, CV_8UC3, cv::Scalar(10, 20, 30)), real_depth(size, CV_32F, cv::Scalar(700));
  real_depth.colRange(0, 2).setTo(500);  // a real surface in front of the object
  real_depth.at<float>(0, 5) = 0.0f;     // a real hole
  cv::Mat render_colour(size, CV_8UC3, cv::Scalar(200, 100, 50)), clean(size, CV_32F, cv::Scalar(600));
  clean.colRange(6, 8).setTo(0);  // the object does not cover the last columns
  cv::Mat sensed = clean.clone();
  sensed.at<float>(1, 3) = 0.0f;  // the sensor model's hole in the object
  sensed.at<float>(2, 3) = 603.0f;
  cv::Mat colour, depth;
  compositeOverReal(real_colour, real_depth, render_colour, clean, sensed, &colour, &depth);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const bool object = u >= 2 && u < 6;
      EXPECT_EQ(colour.at<cv::Vec3b>(v, u), object ? cv::Vec3b(200, 100, 50) : cv::Vec3b(10, 20, 30)) << u << "," << v;
      const float expected = object ? sensed.at<float>(v, u) : real_depth.at<float>(v, u);
      EXPECT_EQ(depth.at<float>(v, u), expected) << u << "," << v;
    }
  }
  EXPECT_THROW(compositeOverReal(real_colour, real_depth, render_colour, clean, sensed.colRange(0, 4), &colour, &depth),
               std::invalid_argument);
}

TEST(FrameRef, ParsesSceneColonImage) {
  EXPECT_EQ(parseFrameRef("900:4"), std::make_pair(900, 4));
  for (const char* bad : {"900", "a:b", "900:", ":4", "900:4x", "-1:3"}) EXPECT_THROW(parseFrameRef(bad), std::invalid_argument) << bad;
}

// Composited on the real Xtion and RealSense frames: the real depth stays wherever the real
// surface is in front of the rendered objects (or the object is not there), and every GT pose
// re-rendered against the composited depth matches its masks.
TEST(RealBackgrounds, CompositedFramesKeepTheRealSurfacesInFrontAndTheirMasksMatchTheGt) {
  const fs::path real = test::realRgbdDataset();
  if (real.empty()) GTEST_SKIP() << "needs ../shared/data/real_rgbd, which is absent";
  test::TempDir dir;
  SceneGeneratorOptions options;
  options.models_dir = real / "models";
  options.object_ids = {1, 8};
  options.any_rotation = true;
  options.backgrounds_dataset = real;
  options.background_frames = {{900, 4}, {901, 0}};
  options.scenes = 1;
  options.frames_per_scene = 2;
  options.instances_per_object = 2;
  options.seed = 3;
  generateDataset(dir.path(), options);
  const auto dataset = Dataset::open(dir.path());
  EXPECT_TRUE(dataset->validate().empty());
  EXPECT_EQ(expectMasksMatchGt(*dataset), 2 * 4);
  const auto backgrounds = Dataset::open(real);
  for (int im_id : {0, 1}) {
    const Frame out = dataset->loadFrame(0, im_id);
    const Frame bg = backgrounds->loadFrame(im_id == 0 ? 900 : 901, im_id == 0 ? 4 : 0);
    EXPECT_EQ(out.camera.intrinsics.fx, bg.camera.intrinsics.fx);  // the frame's own camera
    EXPECT_FALSE(out.camera.cam_from_world.has_value());
    int changed = 0, behind = 0, seen = 0;
    for (int v = 0; v < bg.depth_mm.rows; ++v) {
      for (int u = 0; u < bg.depth_mm.cols; ++u) {
        const float r = bg.depth_mm.at<float>(v, u), o = out.depth_mm.at<float>(v, u);
        if (std::abs(o - r) < 0.2f) continue;  // the stored 0.1 mm units
        ++changed;
        // A changed pixel is an object's: in front of the real surface (within the sensor
        // model's noise) or a hole the sensor model made in it.
        if (r > 0 && o > r + 10.0f) ++behind;
      }
    }
    for (size_t i = 0; i < out.gt_info.size(); ++i) seen += out.gt_info[i].px_count_visib;
    EXPECT_GT(changed, 1000) << im_id;
    EXPECT_EQ(behind, 0) << im_id;
    EXPECT_GT(seen, 1000) << im_id;
  }
}

TEST(RealBackgrounds, AFrameWithoutAPlaneOrDepthIsNamed) {
  test::TempDir dir;
  EXPECT_THROW(loadRealBackgrounds(dir.path(), {}), DataError);
  const fs::path real = test::realRgbdDataset();
  if (real.empty()) GTEST_SKIP() << "needs ../shared/data/real_rgbd, which is absent";
  EXPECT_DATA_ERROR(loadRealBackgrounds(real, {{900, 42}}), ErrorKind::kInvalidValue, "scene_camera.json");
  const auto frames = loadBackgroundFrames(real, {{900, 1}, {900, 2}, {900, 3}});
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].intrinsics.width, 640);
  EXPECT_NEAR(frames[0].intrinsics.fx, 1066.778, 1e-3);
}

}  // namespace lchf::synth
