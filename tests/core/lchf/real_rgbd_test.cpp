// The detector on real sensor data: ../shared/data/real_rgbd (BOP layout). Scene 6 is a real
// LINEMOD Kinect frame with the cat's ground truth; scenes 900 (Asus Xtion) and 901
// (RealSense) hold none of the LINEMOD objects. Only evaluation frames are read here (scene 6,
// 900 images 4-5, 901); the cat's forest is trained from its mesh and our own generated
// background frames. Skips when that folder is absent.
#include <gtest/gtest.h>

#include "dataset/dataset.h"
#include "eval/pose_error.h"
#include "lchf/detect_frame.h"
#include "lchf/detector_presets.h"
#include "lchf/train_object.h"
#include "test_support.h"

namespace lchf::detector {

class RealRgbd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto root = test::realRgbdDataset();
    if (root.empty()) return;
    dataset_ = Dataset::open(root);
    TrainRequest request;  // the defaults, as `lchf train` gives them
    request.obj_id = 6;
    request.training.camera = dataset_->datasetCamera()->intrinsics;
    cat_ = std::make_shared<Forest>(trainObjectForest(*dataset_->model(6), request));
  }
  static void TearDownTestSuite() {
    cat_.reset();
    dataset_.reset();
  }
  void SetUp() override {
    if (!dataset_) GTEST_SKIP() << "needs ../shared/data/real_rgbd, which is absent";
  }
  static FrameDetection detectCat(int scene_id, int im_id, const DetectorOptions& options) {
    const ModelLookup models = [](int obj_id) { return dataset_->model(obj_id); };
    return detectInFrame({cat_}, dataset_->loadFrame(scene_id, im_id), options, models);
  }
  static inline std::shared_ptr<Dataset> dataset_;
  static inline std::shared_ptr<const Forest> cat_;
};

TEST_F(RealRgbd, TheDefaultDetectorFindsTheCatOnTheRealKinectFrame) {
  const Frame frame = dataset_->loadFrame(6, 0);
  ASSERT_EQ(frame.gt.size(), 1u);
  const FrameDetection detection = detectCat(6, 0, DetectorOptions{});
  const auto& hypotheses = detection.objects.at(0).result.hypotheses;
  ASSERT_FALSE(hypotheses.empty());
  EXPECT_TRUE(hypotheses[0].valid);
  const auto model = dataset_->model(6);
  const double error = eval::addError(model->vertices, hypotheses[0].cam_from_model, frame.gt[0].cam_from_model);
  EXPECT_LT(error, 0.1 * dataset_->modelsInfo().at(6).diameter) << "ADD " << error << " mm";
}

TEST_F(RealRgbd, TheCatForestFindsFewCatsInRealClutterWithoutCats) {
  int valid = 0, frames = 0;
  for (const auto& [scene_id, im_id] : std::vector<std::pair<int, int>>{{900, 4}, {900, 5}, {901, 0}}) {
    const FrameDetection detection = detectCat(scene_id, im_id, DetectorOptions{});
    for (const auto& h : detection.objects.at(0).result.hypotheses) valid += h.valid;
    ++frames;
  }
  // The real-data issue's bound is 0.2 false detections per frame and forest on average over
  // every LINEMOD forest (make results measures it); one forest on three frames may have one.
  EXPECT_LE(valid, 1) << valid << " false detections in " << frames << " frames";
}

}  // namespace lchf::detector
