#include "lchf/pose_search.h"

#include <gtest/gtest.h>

#include "eval/pose_error.h"
#include "lchf/detector.h"
#include "lchf/verification.h"
#include "render/rasterizer.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

using test::awkwardRotation;
using test::poseAt;

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

// A frame of `model` at `cam_from_model` in front of a grey wall 150 mm behind its centre.
Modalities sceneWith(const ObjectModel& model, const Rigid3d& cam_from_model) {
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  const Eigen::Vector3d centre = cam_from_model * model.bboxCentre().cast<double>();
  RenderOptions options;
  options.want_colour = true;
  const RenderResult r = render(kCamera, {{&model, cam_from_model}, {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, centre.z() + 150})}}, options);
  Modalities m;
  m.depth_mm = r.depth_mm;
  m.colour = r.colour;
  return m;
}

}  // namespace

TEST(PoseSearch, TableHoldsTheVisibleSurfaceOfEveryView) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const PoseSearchTable table = buildPoseSearchTable(cup);
  ASSERT_EQ(table.views.size(), 642u);  // level 3
  EXPECT_EQ(table.coarse_views, 162u);  // its first level-2 vertices
  EXPECT_NEAR(table.diameter_mm, cup.diameter(), 1e-6);
  for (const PoseSearchTable::View& view : table.views) {
    ASSERT_EQ(view.points.size(), 300u);
    ASSERT_EQ(view.chroma.size(), view.points.size());
    for (const Eigen::Vector3f& p : view.points) {
      // Back in the model frame, inside the model's bounding box.
      const Eigen::Vector3f in_model = view.cam_from_model.transpose() * p + table.centre_in_model;
      EXPECT_TRUE(((in_model - cup.bboxMin()).array() >= -0.5f).all() &&
                  ((cup.bboxMin() + cup.bboxSize() - in_model).array() >= -0.5f).all())
          << in_model.transpose();
    }
  }
}

TEST(PoseSearch, EmptyMeshIsRejected) {
  EXPECT_THROW(buildPoseSearchTable(ObjectModel{}), std::invalid_argument);
}

TEST(PoseSearch, TablesAreCachedByMeshContent) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const ObjectModel copy = cup;  // another address, the same mesh
  ObjectModel moved = cup;
  for (Eigen::Vector3f& v : moved.vertices) v.x() += 1.0f;
  const auto a = loadOrBuildPoseSearchTable(cup), b = loadOrBuildPoseSearchTable(copy), c = loadOrBuildPoseSearchTable(moved);
  // Nothing is kept in memory: each call gives its own table, the same for the same content.
  EXPECT_NE(a.get(), b.get());
  ASSERT_EQ(a->views.size(), b->views.size());
  ASSERT_FALSE(a->views.empty());
  EXPECT_EQ(a->views[3].points, b->views[3].points);
  ASSERT_EQ(a->views.size(), c->views.size());
  EXPECT_NE(a->views[3].points, c->views[3].points);  // the moved mesh's own table
}

TEST(PoseSearch, AgreementCountsSurfaceForOccludersNeitherAndSeeingThroughAgainst) {
  const ObjectModel carton = synth::bundledObject(2).model;
  const PoseSearchTable table = buildPoseSearchTable(carton);
  const PoseSearchTable::View& view = table.views[5];
  const Eigen::Vector3f centre(30, -20, 800);
  const Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // the view as rendered, centre moved
  // The model alone at the pose those points describe.
  const Eigen::Matrix3d cam_from_model = view.cam_from_model.cast<double>();
  const RenderResult r = render(kCamera, {{&carton, poseAt(carton, cam_from_model, centre.cast<double>())}});
  const float tol = 10.0f;
  const cv::Mat nothing = r.depth_mm == 0.0f;
  auto scoreWithDepth = [&](float shift) {
    Modalities m;
    m.depth_mm = r.depth_mm + shift;  // a new matrix: r.depth_mm is not touched
    m.depth_mm.setTo(0.0f, nothing);
    return poseAgreement(view, view.points.size(), rotation, centre, PoseSearchImage(m), kCamera, tol);
  };
  EXPECT_GT(scoreWithDepth(0.0f), 0.9);
  // Everything measured 50 mm in front: an occluder hides the object, no evidence either way.
  EXPECT_NEAR(scoreWithDepth(-50.0f), 0.0, 0.05);
  // Everything 50 mm behind: the camera sees through where the object would be.
  EXPECT_LT(scoreWithDepth(50.0f), -0.9);
  // No measurement at all.
  Modalities m;
  m.depth_mm = cv::Mat::zeros(r.depth_mm.size(), CV_32F);
  EXPECT_EQ(poseAgreement(view, view.points.size(), rotation, centre, PoseSearchImage(m), kCamera, tol), 0.0);
  // Colour: the carton's own render agrees, a grey one agrees on depth only (0.2 of the weight).
  RenderOptions colour_options;
  colour_options.want_colour = true;
  const RenderResult coloured = render(kCamera, {{&carton, poseAt(carton, cam_from_model, centre.cast<double>())}}, colour_options);
  m.depth_mm = r.depth_mm;
  m.colour = coloured.colour;
  const double with_colour = poseAgreement(view, view.points.size(), rotation, centre, PoseSearchImage(m), kCamera, tol);
  m.colour = cv::Mat(coloured.colour.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  const double grey = poseAgreement(view, view.points.size(), rotation, centre, PoseSearchImage(m), kCamera, tol);
  EXPECT_GT(with_colour, 0.8);
  EXPECT_LT(grey, 0.5 * with_colour);
}

TEST(PoseSearch, FindsAnAwkwardPoseFromAPeakOffItsCentre) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const auto table = loadOrBuildPoseSearchTable(cup);
  const Eigen::Vector3d centre(40, 30, 750);
  const Rigid3d truth = poseAt(cup, awkwardRotation(), centre);
  const Modalities scene = sceneWith(cup, truth);
  const std::vector<Eigen::Vector3f> points = eval::evaluationPoints(cup);
  // The vote peaks of the bin-picking set lie 10-25 mm off the centre.
  const std::vector<SearchedPose> found = searchPoses(*table, centre + Eigen::Vector3d(12, -9, 10), PoseSearchImage(scene), kCamera);
  ASSERT_EQ(found.size(), 4u);
  for (size_t i = 1; i < found.size(); ++i) EXPECT_LE(found[i].score, found[i - 1].score);
  // The truth is among the candidates the verification chooses from, refined to within 2 mm.
  double best_error = 1e9;
  for (const SearchedPose& f : found) {
    const Eigen::Matrix3d r = f.cam_from_model_rotation.toRotationMatrix().cast<double>();
    best_error = std::min(best_error, eval::addError(points, poseAt(cup, r, f.centre_in_cam), truth));
  }
  EXPECT_LT(best_error, 2.0);
  // The handle side is told apart: the truth turned half a turn about the cup's axis scores
  // far below it (the search's candidates that beat the truth by a hair are other poses that
  // explain the same depth; the rendering verification chooses among them).
  const SearchedPose at_truth = refinePose(*table, Eigen::Quaternionf(awkwardRotation().cast<float>()), centre, PoseSearchImage(scene), kCamera);
  const Eigen::Matrix3d turned = awkwardRotation() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto view_points = [&](const Eigen::Matrix3d& rotation) {
    // The score of a pose as it is, without refinement: through the view nearest to it.
    const PoseSearchTable::View& view = table->views[nearestView(*table, rotation.cast<float>(), centre.cast<float>())];
    return poseAgreement(view, view.points.size(), rotation.cast<float>() * view.cam_from_model.transpose(),
                         centre.cast<float>(), PoseSearchImage(scene), kCamera, 10.0f);
  };
  EXPECT_GT(at_truth.score, 0.9);
  EXPECT_GT(view_points(awkwardRotation()), 0.9);
  EXPECT_LT(view_points(turned), 0.0);
}

// The search's early rejection (PoseSearchOptions::min_coarse, the detector's
// search.min_coarse_agreement): a peak on a bare wall, where nothing looks like the cup, is not
// refined and gives no poses at the detector's default; with the cup there it still gives its
// poses, whose coarse scores are far above it.
TEST(PoseSearch, APeakWhereNothingLooksLikeTheObjectIsNotRefined) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const auto table = loadOrBuildPoseSearchTable(cup);
  const Eigen::Vector3d centre(40, 30, 750);
  const Modalities with_cup = sceneWith(cup, poseAt(cup, awkwardRotation(), centre));
  Modalities wall_only = with_cup;
  wall_only.depth_mm = cv::Mat(480, 640, CV_32F, cv::Scalar(centre.z() + 150.0));
  PoseSearchOptions options;
  options.min_coarse = DetectorOptions{}.search.min_coarse_agreement;
  ASSERT_GT(options.min_coarse, 0.0);
  EXPECT_TRUE(searchPoses(*table, centre, PoseSearchImage(wall_only), kCamera, options).empty());
  EXPECT_FALSE(searchPoses(*table, centre, PoseSearchImage(wall_only), kCamera).empty());  // without it: refined anyway
  EXPECT_EQ(searchPoses(*table, centre, PoseSearchImage(with_cup), kCamera, options).size(), 4u);
}

TEST(PoseSearch, RefinementConvergesFromASmallError) {
  const ObjectModel carton = synth::bundledObject(2).model;
  const auto table = loadOrBuildPoseSearchTable(carton);
  const Eigen::Vector3d centre(-60, 20, 800);
  const Rigid3d truth = poseAt(carton, awkwardRotation(), centre);
  const Modalities scene = sceneWith(carton, truth);
  const Eigen::Matrix3d off = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix() * awkwardRotation();
  const Eigen::Vector3d start = centre + Eigen::Vector3d(10, 8, -9);
  const std::vector<Eigen::Vector3f> points = eval::evaluationPoints(carton);
  const double before = eval::addError(points, poseAt(carton, off, start), truth);
  const SearchedPose refined = refinePose(*table, Eigen::Quaternionf(off.cast<float>()), start, PoseSearchImage(scene), kCamera);
  const Eigen::Matrix3d r = refined.cam_from_model_rotation.toRotationMatrix().cast<double>();
  const double after = eval::addError(points, poseAt(carton, r, refined.centre_in_cam), truth);
  EXPECT_GT(before, 15.0);
  EXPECT_LT(after, 5.0);
}

// The detector chooses among a place's candidates by verification score x sqrt(explained
// pixels): the score is a fraction of the candidate's own pixels, the count says how much of the
// image it accounts for.
TEST(PoseSearch, VerificationCountsThePixelsAPoseExplains) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Eigen::Vector3d centre(40, 30, 750);
  const Rigid3d truth = poseAt(cup, awkwardRotation(), centre);
  const Modalities bare = sceneWith(cup, truth);
  const Modalities scene = computeModalities(bare.colour, bare.depth_mm, kCamera);
  RenderResult buffer;
  long explained_truth = -1, explained_turned = -1;
  const double v_truth = verificationScore(cup, truth, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained_truth);
  // Every pixel of the cup alone is explained by its own pose.
  const long cup_pixels = cv::countNonZero(render(kCamera, {{&cup, truth}}).depth_mm > 0.0f);
  EXPECT_EQ(explained_truth, cup_pixels);
  EXPECT_GT(v_truth, 0.9);
  // Half a turn about the cup's axis: the handle on the other side, seen through to the wall.
  const Rigid3d turned = poseAt(cup, awkwardRotation() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(), centre);
  const double v_turned = verificationScore(cup, turned, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained_turned);
  EXPECT_LT(explained_turned, explained_truth);
  EXPECT_GT(v_truth * std::sqrt(double(explained_truth)), v_turned * std::sqrt(double(explained_turned)));
  // Nothing drawn: nothing explained.
  const Rigid3d behind(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -500));
  EXPECT_EQ(verificationScore(cup, behind, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained_turned), 0.0);
  EXPECT_EQ(explained_turned, 0);
}

}  // namespace lchf::detector
