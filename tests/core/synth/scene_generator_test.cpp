#include "synth/scene_generator.h"

#include <gtest/gtest.h>

#include "dataset/dataset.h"
#include "dataset/images.h"
#include "render/visibility.h"
#include "test_support.h"
#include "util/atomic_file.h"

#include <array>
#include <map>

#include <nlohmann/json.hpp>

namespace lchf::synth {
namespace fs = std::filesystem;

namespace {

SceneGeneratorOptions smallOptions() {
  SceneGeneratorOptions options;
  options.frames_per_scene = 3;
  options.instances_per_object = 2;
  options.distractors = 2;
  options.seed = 11;
  return options;
}

}  // namespace

TEST(SceneGenerator, WritesALoadableBopDatasetWhoseMasksMatchTheGt) {
  test::TempDir dir;
  const auto summary = generateDataset(dir.path(), smallOptions());
  EXPECT_EQ(summary.frames, 3);
  EXPECT_EQ(summary.instances, 3 * 4);
  const auto dataset = Dataset::open(dir.path());
  EXPECT_TRUE(dataset->validate().empty());
  const auto scene = dataset->scene(0);
  for (int im_id : scene->imageIds()) {
    const Frame frame = dataset->loadFrame(0, im_id);
    ASSERT_TRUE(frame.hasDepth());
    ASSERT_TRUE(frame.camera.cam_from_world.has_value());
    ASSERT_EQ(frame.gt.size(), 4u);
    ASSERT_EQ(frame.gt_info.size(), 4u);
    // Re-render every GT pose against the stored depth: the stored masks and statistics agree.
    std::vector<PosedModel> posed;
    for (const GtInstance& g : frame.gt) posed.push_back({dataset->model(g.obj_id), g.cam_from_model});
    const auto visibility = computeVisibility(frame.camera.intrinsics, frame.depth_mm, posed);
    for (size_t i = 0; i < posed.size(); ++i) {
      const cv::Mat mask = readMaskImage(scene->layout.mask(im_id, static_cast<int>(i)));
      const cv::Mat visib = readMaskImage(scene->layout.maskVisib(im_id, static_cast<int>(i)));
      EXPECT_EQ(cv::countNonZero(mask != visibility[i].mask), 0);
      // The stored depth went through 0.1 mm quantisation: allow a handful of boundary pixels.
      EXPECT_LE(cv::countNonZero(visib != visibility[i].mask_visib), 5);
      EXPECT_EQ(frame.gt_info[i].px_count_all, visibility[i].info.px_count_all);
      EXPECT_EQ(frame.gt_info[i].bbox_obj, visibility[i].info.bbox_obj);
      EXPECT_GT(frame.gt_info[i].px_count_all, 200);
    }
    // cam_from_world is consistent: every object's world pose is the same in every frame.
  }
  const Frame f0 = dataset->loadFrame(0, 0), f2 = dataset->loadFrame(0, 2);
  for (size_t i = 0; i < f0.gt.size(); ++i) {
    const Rigid3d w0 = f0.camera.cam_from_world->inverse() * f0.gt[i].cam_from_model;
    const Rigid3d w2 = f2.camera.cam_from_world->inverse() * f2.gt[i].cam_from_model;
    EXPECT_LT((w0.translation - w2.translation).norm(), 1e-6);
    EXPECT_LT((w0.rotation - w2.rotation).norm(), 1e-9);
  }
}

TEST(SceneGenerator, WritesTheToolkitsTestTargetsAndEvaluationModels) {
  test::TempDir dir;
  SceneGeneratorOptions options = smallOptions();
  options.scenes = 2;
  generateDataset(dir.path(), options);
  const auto dataset = Dataset::open(dir.path());
  // test_targets_bop19.json: per scene, image and object the instances at least 10% visible.
  const nlohmann::json targets = nlohmann::json::parse(readFile(dir / "test_targets_bop19.json"));
  ASSERT_TRUE(targets.is_array());
  std::map<std::array<int, 3>, int> expected;
  for (int scene_id : dataset->sceneIds()) {
    for (int im_id : dataset->scene(scene_id)->imageIds()) {
      const Frame frame = dataset->loadFrame(scene_id, im_id);
      for (size_t i = 0; i < frame.gt.size(); ++i)
        if (frame.gt_info[i].visib_fract >= 0.1) ++expected[{scene_id, im_id, frame.gt[i].obj_id}];
    }
  }
  ASSERT_FALSE(expected.empty());
  std::map<std::array<int, 3>, int> written;
  for (const auto& t : targets) written[{t.at("scene_id").get<int>(), t.at("im_id").get<int>(), t.at("obj_id").get<int>()}] = t.at("inst_count").get<int>();
  EXPECT_EQ(written, expected);
  // models_eval/ holds the same meshes and models_info.json as models/.
  for (const char* name : {"models_info.json", "obj_000001.ply", "obj_000002.ply"})
    EXPECT_EQ(readFile(dir / "models_eval" / name), readFile(dir / "models" / name)) << name;
}

TEST(SceneGenerator, SameSeedSameBytes) {
  test::TempDir a, b, c;
  generateDataset(a.path(), smallOptions());
  generateDataset(b.path(), smallOptions());
  SceneGeneratorOptions other = smallOptions();
  other.seed = 12;
  generateDataset(c.path(), other);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a.path())) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a.path());
    EXPECT_EQ(readFile(entry.path()), readFile(b.path() / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 20);
  EXPECT_NE(readFile(a / "test/000000/depth/000000.png"), readFile(c / "test/000000/depth/000000.png"));
}

TEST(SceneGenerator, BadOptionsAreRejectedWithTheFieldName) {
  SceneGeneratorOptions options;
  options.object_ids = {9};
  EXPECT_NE(options.validate().find("object_ids"), std::string::npos);
  options = SceneGeneratorOptions();
  options.frames_per_scene = 0;
  EXPECT_NE(options.validate().find("frames_per_scene"), std::string::npos);
  EXPECT_EQ(SceneGeneratorOptions().validate(), "");
  test::TempDir dir;
  EXPECT_THROW(generateDataset(dir.path(), options), std::invalid_argument);
}

TEST(SceneGenerator, CancelStopsEarly) {
  test::TempDir dir;
  CancelFlag flag;
  flag.cancel();
  EXPECT_THROW(generateDataset(dir.path(), smallOptions(), &flag), Cancelled);
  EXPECT_FALSE(fs::exists(dir / "test/000000/scene_gt.json"));
}

}  // namespace lchf::synth
