#include "annotation/bop_export.h"

#include <gtest/gtest.h>

#include "dataset/bop_json.h"
#include "dataset/images.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::annotation {
namespace fs = std::filesystem;
namespace {

struct Generated {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  Generated() {
    synth::SceneGeneratorOptions options;
    options.frames_per_scene = 3;
    options.instances_per_object = 1;
    options.distractors = 1;
    options.seed = 5;
    synth::generateDataset(dir / "data", options);
    dataset = Dataset::open(dir / "data");
  }
};

TEST(AnnotationBopExport, ImportThenExportReproducesTheScene) {
  Generated g;
  const AnnotationProject project = importBopScene(*g.dataset, 0, 1);
  EXPECT_EQ(project.reference_im_id, 1);
  EXPECT_EQ(project.cameras.size(), 3u);
  ASSERT_EQ(project.instances.size(), 2u);
  for (const auto& [im_id, c] : project.cameras) EXPECT_EQ(c.provenance, Provenance::kImported);

  const fs::path out = g.dir / "export" / "000000";
  const ExportSummary summary = exportBopScene(project, *g.dataset, out);
  EXPECT_EQ(summary.frames, 3);
  EXPECT_EQ(summary.instances, 6);
  EXPECT_TRUE(summary.unregistered.empty());
  const auto scene = g.dataset->scene(0);
  const SceneGt gt = bop::readSceneGt(out / "scene_gt.json");
  const SceneCameras cameras = bop::readSceneCameras(out / "scene_camera.json");
  const SceneGtInfo info = bop::readSceneGtInfo(out / "scene_gt_info.json");
  for (int im_id : scene->imageIds()) {
    ASSERT_EQ(gt.at(im_id).size(), scene->gt.at(im_id).size());
    EXPECT_EQ(cameras.at(im_id).intrinsics.matrix(), scene->cameras.at(im_id).intrinsics.matrix());
    EXPECT_EQ(cameras.at(im_id).depth_scale, scene->cameras.at(im_id).depth_scale);
    ASSERT_TRUE(cameras.at(im_id).cam_from_world.has_value());
    EXPECT_LT((cameras.at(im_id).cam_from_world->translation - scene->cameras.at(im_id).cam_from_world->translation).norm(), 1e-3);
    for (size_t i = 0; i < gt.at(im_id).size(); ++i) {
      EXPECT_EQ(gt.at(im_id)[i].obj_id, scene->gt.at(im_id)[i].obj_id);
      EXPECT_LT((gt.at(im_id)[i].cam_from_model.translation - scene->gt.at(im_id)[i].cam_from_model.translation).norm(), 1e-3);
      EXPECT_EQ(info.at(im_id)[i].px_count_all, scene->gt_info.at(im_id)[i].px_count_all);
      EXPECT_NEAR(info.at(im_id)[i].visib_fract, scene->gt_info.at(im_id)[i].visib_fract, 0.01);
      const cv::Mat mask = readMaskImage(bop::SceneLayout{out}.mask(im_id, static_cast<int>(i)));
      EXPECT_EQ(cv::countNonZero(mask != readMaskImage(scene->layout.mask(im_id, static_cast<int>(i)))), 0);
    }
    EXPECT_TRUE(fs::exists(bop::SceneLayout{out}.depth(im_id)));
    EXPECT_TRUE(fs::exists(bop::SceneLayout{out}.rgbPng(im_id)));
  }
  // The export is itself a dataset scene that opens and validates.
  fs::create_directories(g.dir / "copy" / "test");
  fs::copy(g.dir / "data" / "models", g.dir / "copy" / "models", fs::copy_options::recursive);
  fs::copy(out, g.dir / "copy" / "test" / "000000", fs::copy_options::recursive);
  EXPECT_TRUE(Dataset::open(g.dir / "copy")->validate().empty());
}

TEST(AnnotationBopExport, UnregisteredFramesAreWrittenWithoutPoseOrGt) {
  Generated g;
  AnnotationProject project = importBopScene(*g.dataset, 0, 0);
  project.cameras.erase(2);
  const ExportSummary summary = exportBopScene(project, *g.dataset, g.dir / "out");
  EXPECT_EQ(summary.unregistered, std::vector<int>{2});
  const SceneCameras cameras = bop::readSceneCameras(g.dir / "out" / "scene_camera.json");
  EXPECT_FALSE(cameras.at(2).cam_from_world.has_value());
  EXPECT_EQ(bop::readSceneGt(g.dir / "out" / "scene_gt.json").count(2), 0u);
}

TEST(AnnotationBopExport, ImportWithoutCameraPosesUsesTheReferenceCamera) {
  Generated g;
  SceneCameras cameras = g.dataset->scene(0)->cameras;
  for (auto& [im_id, c] : cameras) c.cam_from_world.reset();
  bop::writeSceneCameras(g.dir / "data" / "test" / "000000" / "scene_camera.json", cameras);
  const auto reopened = Dataset::open(g.dir / "data");
  const AnnotationProject project = importBopScene(*reopened, 0, 2);
  ASSERT_EQ(project.cameras.size(), 1u);
  EXPECT_EQ(project.cameras.at(2).provenance, Provenance::kReference);
  const auto& gt = reopened->scene(0)->gt.at(2);
  EXPECT_EQ(project.instances.at(1).world_from_model.translation, gt[0].cam_from_model.translation);
  EXPECT_THROW(importBopScene(*reopened, 0, 17), DataError);
}

}  // namespace
}  // namespace lchf::annotation
