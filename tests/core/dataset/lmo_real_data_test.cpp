// Tests on real data: ../shared/data/lmo_scene2_rgb (Linemod-Occluded, 24 frames, 8 meshes).
// They skip when that folder is absent.
#include <gtest/gtest.h>

#include <cstdlib>

#include "dataset/dataset.h"
#include "test_support.h"

namespace lchf {

class LmoRealData : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::lmoDataset();
    if (root_.empty()) GTEST_SKIP() << "needs ../shared/data/lmo_scene2_rgb, which is absent";
    dataset_ = Dataset::open(root_);
  }
  std::filesystem::path root_;
  std::shared_ptr<Dataset> dataset_;
};

TEST_F(LmoRealData, AllFramesAndMeshesLoad) {
  EXPECT_EQ(dataset_->objectIds(), (std::vector<int>{1, 5, 6, 8, 9, 10, 11, 12}));
  EXPECT_TRUE(dataset_->validate().empty());
  for (int obj_id : dataset_->objectIds()) {
    const auto model = dataset_->model(obj_id);
    EXPECT_GT(model->faces.size(), 1000u);
    EXPECT_EQ(model->colours.size(), model->vertices.size());
    // Our exact diameter agrees with the one BOP published.
    EXPECT_NEAR(model->diameter(), dataset_->modelsInfo().at(obj_id).diameter, 0.5) << obj_id;
    EXPECT_TRUE(model->bboxSize().cast<double>().isApprox(dataset_->modelsInfo().at(obj_id).size, 1e-3));
  }
  EXPECT_EQ(dataset_->modelsInfo().at(10).symmetries_discrete.size(), 1u);
  ASSERT_EQ(dataset_->sceneIds(), std::vector<int>{2});
  const auto scene = dataset_->scene(2);
  ASSERT_EQ(scene->imageIds().size(), 24u);
  for (int im_id : scene->imageIds()) {
    const Frame frame = dataset_->loadFrame(2, im_id);
    EXPECT_EQ(frame.colour.cols, 640);
    EXPECT_EQ(frame.colour.rows, 480);
    EXPECT_FALSE(frame.hasDepth());
    EXPECT_GE(frame.gt.size(), 6u);  // 8 objects, some not annotated in some frames
    EXPECT_LE(frame.gt.size(), 8u);
    EXPECT_EQ(frame.gt_info.size(), frame.gt.size());
  }
}

// Pins the pose and intrinsics conventions: the projected mesh's bounding box must agree with
// the bbox_obj that BOP computed from its own renderer.
TEST_F(LmoRealData, ProjectedMeshBoundingBoxesMatchBbobObj) {
  const auto scene = dataset_->scene(2);
  int checked = 0;
  double worst = 0.0;
  for (int im_id : scene->imageIds()) {
    const auto& instances = scene->gt.at(im_id);
    const auto& infos = scene->gt_info.at(im_id);
    const Intrinsics& k = scene->cameras.at(im_id).intrinsics;
    for (size_t i = 0; i < instances.size(); ++i) {
      const auto model = dataset_->model(instances[i].obj_id);
      double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
      for (const auto& v : model->vertices) {
        const Eigen::Vector2d uv = k.project(instances[i].cam_from_model * v.cast<double>());
        u0 = std::min(u0, uv.x()), v0 = std::min(v0, uv.y());
        u1 = std::max(u1, uv.x()), v1 = std::max(v1, uv.y());
      }
      // BOP's bbox: the first covered pixel and last minus first (the toolkit's calc_2d_bbox).
      const BBox& b = infos[i].bbox_obj;
      const double errors[4] = {std::abs(u0 - b.x), std::abs(v0 - b.y), std::abs(u1 - (b.x + b.width)),
                                std::abs(v1 - (b.y + b.height))};
      for (double e : errors) {
        EXPECT_LE(e, 3.0) << "im " << im_id << " gt " << i << " obj " << instances[i].obj_id;
        worst = std::max(worst, e);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 188);  // every annotated instance of the 24 frames
  std::printf("bbox_obj agreement: worst edge error %.2f px over %d instances\n", worst, checked);
}

TEST_F(LmoRealData, InfoCommandPrintsTheDataset) {
  const std::string command = std::string(LCHF_LCHF_BINARY) + " info " + root_.string() + " > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

}  // namespace lchf
