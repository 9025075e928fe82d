// The shared train and per-frame detect paths of `lchf train/detect` and the studio.
#include <gtest/gtest.h>

#include "dataset/dataset.h"
#include "lchf/detect_frame.h"
#include "lchf/train_object.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

TrainRequest smallRequest() {
  TrainRequest r;
  r.obj_id = 1;
  r.training.viewpoints.level = 0;
  r.training.patch_stride_px = 12;
  r.forest.trees = 2;
  return r;
}

TEST(TrainRequest, ValidateNamesTheField) {
  TrainRequest r = smallRequest();
  EXPECT_EQ(r.validate(), "");
  r.patch_fraction = 0.0;
  EXPECT_NE(r.validate().find("patch_fraction"), std::string::npos);
  r = smallRequest();
  r.forest.trees = 0;
  EXPECT_EQ(r.validate().rfind("forest.", 0), 0u) << r.validate();
  r = smallRequest();
  r.training.viewpoints.level = 9;
  EXPECT_EQ(r.validate().rfind("training.", 0), 0u) << r.validate();
  r = smallRequest();
  r.obj_id = 0;
  EXPECT_NE(r.validate().find("obj_id"), std::string::npos);
  EXPECT_THROW(parseFeatureSet("infrared"), std::invalid_argument);
  for (FeatureSet s : {FeatureSet::kRgbD, FeatureSet::kRgbOnly, FeatureSet::kDepthOnly}) {
    EXPECT_EQ(parseFeatureSet(featureSetName(s)), s);
  }
}

struct Fixture {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  std::shared_ptr<const Forest> forest;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture fx;
    synth::SceneGeneratorOptions scene;
    scene.object_ids = {1};
    scene.instances_per_object = 2;
    scene.frames_per_scene = 1;
    scene.seed = 3;
    synth::generateDataset(fx.dir.path(), scene);
    fx.dataset = Dataset::open(fx.dir.path());
    fx.forest = std::make_shared<Forest>(trainObjectForest(*fx.dataset->model(1), smallRequest()));
    return fx;
  }();
  return f;
}

TEST(TrainObjectForest, StoresTheRequestWithTheTrees) {
  const Forest& forest = *fixture().forest;
  EXPECT_EQ(forest.obj_id, 1);
  EXPECT_EQ(forest.trees.size(), 2u);
  EXPECT_NEAR(forest.patch.side_mm, 2.0 / 3.0 * fixture().dataset->model(1)->bboxSize().maxCoeff(), 1e-3);
  EXPECT_EQ(forest.training.viewpoints.level, 0);
  EXPECT_GT(forest.training_patches, 0);
}

TEST(TrainObjectForest, CancelThrowsAndInvalidRequestIsRefused) {
  CancelFlag cancel;
  cancel.cancel();
  EXPECT_THROW(trainObjectForest(*fixture().dataset->model(1), smallRequest(), &cancel), Cancelled);
  TrainRequest bad = smallRequest();
  bad.forest.trees = 0;
  EXPECT_THROW(trainObjectForest(*fixture().dataset->model(1), bad), std::invalid_argument);
}

TEST(DetectInFrame, EqualsTheDetectorRunDirectly) {
  Fixture& fx = fixture();
  const Frame frame = fx.dataset->loadFrame(0, 0);
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = 2;
  const ModelLookup models = [&](int id) { return fx.dataset->model(id); };
  const FrameDetection both = detectInFrame({fx.forest, fx.forest}, frame, options, models);
  ASSERT_EQ(both.objects.size(), 2u);
  const Modalities m = computeModalities(frame.colour, frame.depth_mm, frame.camera.intrinsics, fx.forest->modalities);
  const DetectionResult direct = detect(*fx.forest, m, frame.camera.intrinsics, options, fx.dataset->model(1).get());
  ASSERT_FALSE(direct.hypotheses.empty());
  for (const ObjectDetection& object : both.objects) {
    EXPECT_EQ(object.obj_id, 1);
    ASSERT_EQ(object.result.hypotheses.size(), direct.hypotheses.size());
    for (size_t i = 0; i < direct.hypotheses.size(); ++i) {
      EXPECT_DOUBLE_EQ(object.result.hypotheses[i].score, direct.hypotheses[i].score);
      EXPECT_TRUE(object.result.hypotheses[i].cam_from_model.translation.isApprox(direct.hypotheses[i].cam_from_model.translation));
    }
    EXPECT_EQ(object.result.trace.size(), 3u);  // iterations 0, 1 and the final vote
  }
  EXPECT_GT(both.seconds, 0.0);
}

TEST(DetectInFrame, RefusesFramesWithoutDepthAndStopsWhenCancelled) {
  Fixture& fx = fixture();
  Frame frame = fx.dataset->loadFrame(0, 0);
  CancelFlag cancel;
  cancel.cancel();
  EXPECT_THROW(detectInFrame({fx.forest}, frame, {}, nullptr, &cancel), Cancelled);
  frame.depth_mm = cv::Mat();
  try {
    detectInFrame({fx.forest}, frame, {}, nullptr);
    ADD_FAILURE() << "expected an error for a frame without depth";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no depth"), std::string::npos);
  }
}

}  // namespace
}  // namespace lchf::detector
