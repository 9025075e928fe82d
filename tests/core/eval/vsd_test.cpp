// Visible Surface Discrepancy (issue 5, "optionally BOP's VSD"): a hand-computed case on small
// depth images, then rendered cases: the exact pose, a pose turned under the object's symmetry
// (VSD sees no difference where ADD does), a shifted pose, an occluded instance, and the
// evaluation counting ground-truth poses as correct under VSD.
#include "eval/vsd.h"

#include <gtest/gtest.h>

#include "dataset/dataset.h"
#include "eval/evaluate.h"
#include "eval/pose_error.h"
#include "render/rasterizer.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf::eval {
namespace {

cv::Mat row(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32F);
  int i = 0;
  for (float v : values) m.at<float>(0, i++) = v;
  return m;
}

TEST(Vsd, HandComputedPixels) {
  // Pixel by pixel (delta 15, tau 20): 0 neither rendered; 1 both visible and aligned; 2 the
  // estimate 30 mm behind (visible because the truth is, misaligned); 3 truth only; 4 estimate
  // only (10 mm behind the measurement: visible); 5 both hidden 100 mm behind an occluder;
  // 6 truth where nothing was measured (visible). Union {1, 2, 3, 4, 6}, wrong {2, 3, 4, 6}.
  const cv::Mat measured = row({500, 500, 500, 500, 500, 500, 0});
  const cv::Mat truth = row({0, 500, 500, 500, 0, 600, 700});
  const cv::Mat estimate = row({0, 500, 530, 0, 510, 600, 0});
  EXPECT_DOUBLE_EQ(vsdFromDepths(estimate, truth, measured), 4.0 / 5.0);
  // 15 mm off instead of 30 at pixel 2: within tau, so one wrong pixel fewer.
  EXPECT_DOUBLE_EQ(vsdFromDepths(row({0, 500, 515, 0, 510, 600, 0}), truth, measured), 3.0 / 5.0);
  // The same estimate as the truth: nothing wrong. Nothing visible at all: 1.
  EXPECT_DOUBLE_EQ(vsdFromDepths(truth, truth, measured), 0.0);
  EXPECT_DOUBLE_EQ(vsdFromDepths(row({0, 0}), row({0, 0}), row({500, 500})), 1.0);
}

Intrinsics camera() { return {575.0, 575.0, 319.5, 239.5, 640, 480}; }

Rigid3d turnedAbout(const Rigid3d& p, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  return Rigid3d(p.rotation * Eigen::AngleAxisd(angle, axis).toRotationMatrix(), p.translation + t);
}

TEST(Vsd, RenderedPosesSymmetryShiftAndOcclusion) {
  const ObjectModel box = test::makeBox(100, 60, 40);
  const Rigid3d truth(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(), {0, 0, 700});
  RenderResult scene;
  renderInto(camera(), {{&box, truth}}, {}, &scene);
  const cv::Mat measured = scene.depth_mm.clone();
  EXPECT_NEAR(vsdError(box, truth, truth, measured, camera()), 0.0, 1e-12);
  // Half a turn about the box's own axis: the same visible surface (up to rasterisation at the
  // edges), while ADD calls it 117 mm wrong.
  const Rigid3d turned = turnedAbout(truth, M_PI, Eigen::Vector3d::UnitZ());
  EXPECT_LT(vsdError(box, turned, truth, measured, camera()), 0.05);
  EXPECT_GT(addError(box.vertices, turned, truth), 100.0);
  // Shifted sideways by half its length: much of the visible surface is wrong.
  const Rigid3d shifted(truth.rotation, truth.translation + Eigen::Vector3d(50, 0, 0));
  const double e_shift = vsdError(box, shifted, truth, measured, camera());
  EXPECT_GT(e_shift, 0.3);
  EXPECT_LT(e_shift, 1.0);
  // Hidden behind a plate in front of its left half: the right pose is still right (the hidden
  // part is invisible at both), and the shift is still wrong.
  const ObjectModel plate = test::makeBox(200, 400, 5);
  RenderResult occluded;
  renderInto(camera(), {{&box, truth}, {&plate, Rigid3d(Eigen::Matrix3d::Identity(), {-100, 0, 600})}}, {}, &occluded);
  EXPECT_NEAR(vsdError(box, truth, truth, occluded.depth_mm, camera()), 0.0, 1e-12);
  EXPECT_GT(vsdError(box, shifted, truth, occluded.depth_mm, camera()), 0.3);
}

TEST(Vsd, EvaluationCountsTheTruthAsCorrectAndAShiftAsWrong) {
  test::TempDir dir;
  synth::SceneGeneratorOptions scene;
  scene.object_ids = {2};
  scene.instances_per_object = 2;
  scene.frames_per_scene = 2;
  scene.seed = 4;
  synth::generateDataset(dir.path(), scene);
  const auto dataset = Dataset::open(dir.path());
  std::vector<ResultRow> exact, shifted;
  for (int im_id : dataset->scene(0)->imageIds()) {
    for (const GtInstance& g : dataset->scene(0)->gt.at(im_id)) {
      ResultRow r;
      r.scene_id = 0, r.im_id = im_id, r.obj_id = g.obj_id, r.score = 1.0, r.cam_from_model = g.cam_from_model;
      exact.push_back(r);
      r.cam_from_model.translation += Eigen::Vector3d(60, 0, 0);
      shifted.push_back(r);
    }
  }
  MatchOptions options;
  options.metric = PoseMetric::kVsd;
  const EvaluationReport good = evaluate(*dataset, exact, options);
  const EvaluationReport bad = evaluate(*dataset, shifted, options);
  ASSERT_EQ(good.objects.count(2), 1u);
  EXPECT_DOUBLE_EQ(good.objects.at(2).pr.best_f1, 1.0);
  EXPECT_LT(good.objects.at(2).mean_tp_error_mm, 0.01);  // the mean VSD of the true positives
  EXPECT_EQ(bad.objects.at(2).pr.best_f1, 0.0);
}

}  // namespace
}  // namespace lchf::eval
