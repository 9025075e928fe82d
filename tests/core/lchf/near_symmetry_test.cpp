#include "lchf/near_symmetry.h"

#include <gtest/gtest.h>

#include "eval/pose_error.h"
#include "lchf/detector.h"
#include "lchf/modalities.h"
#include "lchf/verification.h"
#include "render/rasterizer.h"
#include "synth/bundled_objects.h"
#include "synth/mesh_builder.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

using test::awkwardRotation;
using test::poseAt;

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

double distanceToLine(const Eigen::Vector3d& p, const RevolutionAxis& axis) {
  const Eigen::Vector3d d = p - axis.point;
  return (d - axis.direction * axis.direction.dot(d)).norm();
}

// The cup stands upright in the image (model z up), its handle (model +x) to the right, seen
// from the side 750 mm away, a wall 150 mm behind it.
Rigid3d uprightCup(const ObjectModel& cup) {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(1, 0, 0);   // model x: image right
  r.col(1) = Eigen::Vector3d(0, 0, 1);   // model y: away from the camera
  r.col(2) = Eigen::Vector3d(0, -1, 0);  // model z: image up
  const Eigen::Vector3d centre(0, 0, 750);
  return Rigid3d(r, centre - r * cup.bboxCentre().cast<double>());
}

Modalities frameOf(const std::vector<RenderInstance>& instances) {
  RenderOptions options;
  options.want_colour = true;
  const RenderResult r = render(kCamera, instances, options);
  return computeModalities(r.colour, r.depth_mm, kCamera);
}

// What the detector does with a place's candidates: the one with the best verification score x
// sqrt(explained pixels), the first of equals.
Rigid3d chosenAmong(const ObjectModel& model, const std::vector<Rigid3d>& candidates, const Modalities& scene) {
  RenderResult buffer;
  double best = -1.0;
  Rigid3d chosen;
  for (const Rigid3d& c : candidates) {
    long explained = 0;
    const double v = verificationScore(model, c, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained);
    if (v * std::sqrt(static_cast<double>(explained)) > best) best = v * std::sqrt(static_cast<double>(explained)), chosen = c;
  }
  return chosen;
}

}  // namespace

TEST(RevolutionAxis, FindsTheCupsLatheAxisAndNoneInTheOtherObjects) {
  for (const synth::BundledObject& o : synth::bundledObjects()) {
    const RevolutionAxis axis = bestRevolutionAxis(o.model);
    EXPECT_NEAR(axis.direction.norm(), 1.0, 1e-9);
    if (o.obj_id == 1) {
      // The lathe's axis: model z through the profile's origin, which centring moved to
      // x = -12.5 (the handle makes the bounding box 105 mm wide, the body 80).
      EXPECT_GT(std::abs(axis.direction.z()), 0.9999) << axis.direction.transpose();
      EXPECT_NEAR(axis.point.x(), -12.5, 0.3);
      EXPECT_NEAR(axis.point.y(), 0.0, 0.3);
      EXPECT_GT(axis.surface_fraction, 0.9);
      ASSERT_TRUE(revolutionAxisFor(o.model).has_value());
    } else {
      // Boxes, an elliptic bottle, a camera: well below the threshold.
      EXPECT_LT(axis.surface_fraction, 0.6) << o.name;
      EXPECT_FALSE(revolutionAxisFor(o.model).has_value()) << o.name;
    }
  }
}

TEST(RevolutionAxis, FindsAnAxisOnNoneOfTheModelAxesAndRefusesAnEmptyMesh) {
  // A vase-like lathe, turned and moved so its axis is none of the candidate directions.
  synth::MeshBuilder b;
  b.addLathe({{0, 0}, {25, 0}, {35, 40}, {20, 90}, {24, 120}, {0, 120}}, 40, [](float) { return synth::Rgb{200, 200, 200}; });
  ObjectModel vase = b.build(9);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(31, -17, 5);
  for (Eigen::Vector3f& v : vase.vertices) v = (turn * v.cast<double>() + shift).cast<float>();
  vase.normals.clear();
  vase.computeNormalsIfMissing();
  const RevolutionAxis axis = bestRevolutionAxis(vase);
  const Eigen::Vector3d truth = turn * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, std::abs(axis.direction.dot(truth)))) * 180.0 / M_PI, 0.5);
  EXPECT_LT(distanceToLine(shift, axis), 0.5);
  EXPECT_LT(distanceToLine(turn * Eigen::Vector3d(0, 0, 120) + shift, axis), 1.0);
  EXPECT_GT(axis.surface_fraction, 0.95);
  // A turn about the axis keeps the axis' points in place.
  const Rigid3d t = turnAbout(axis, 1.1);
  EXPECT_LT((t * axis.point - axis.point).norm(), 1e-9);
  EXPECT_LT((t * (axis.point + 50.0 * axis.direction) - (axis.point + 50.0 * axis.direction)).norm(), 1e-9);

  ObjectModel empty;
  EXPECT_THROW(bestRevolutionAxis(empty), std::invalid_argument);
  EXPECT_FALSE(revolutionAxisFor(empty).has_value());
}

// A neighbour in front hides the cup's handle: turning the handle about the axis behind it must
// not change the verification score (it did when the rendered handle's edges and normals were
// compared with the occluder's), while a turn that shows the handle against the open wall
// lowers it.
TEST(RevolutionAxis, VerificationIgnoresWhatAnOccluderHides) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const ObjectModel occluder = test::makeBox(120, 200, 20);
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  const Rigid3d truth = uprightCup(cup);
  const Eigen::Vector3d centre = truth * cup.bboxCentre().cast<double>();
  const Rigid3d wall_pose(Eigen::Matrix3d::Identity(), {0, 0, centre.z() + 150});
  // In front of the cup's right side (the handle's), 80 mm nearer the camera.
  const Rigid3d occluder_pose(Eigen::Matrix3d::Identity(), centre + Eigen::Vector3d(75, 0, -80));
  const Modalities scene = frameOf({{&cup, truth}, {&occluder, occluder_pose}, {&wall, wall_pose}});
  const RevolutionAxis axis = *revolutionAxisFor(cup);
  RenderResult buffer;
  long explained = 0;
  const double at_truth = verificationScore(cup, truth, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained);
  EXPECT_GT(at_truth, 0.8);
  for (double degrees : {-30.0, -15.0, 15.0, 30.0}) {
    const Rigid3d turned = truth * turnAbout(axis, degrees * M_PI / 180.0);
    EXPECT_NEAR(verificationScore(cup, turned, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained), at_truth, 0.01)
        << degrees << " degrees";
  }
  // Half a turn: the handle on the open left side, where the camera sees the wall.
  const Rigid3d shown = truth * turnAbout(axis, M_PI);
  EXPECT_LT(verificationScore(cup, shown, scene, kCamera, ModalityOptions{}, 15.0, &buffer, &explained), at_truth - 0.05);
}

// A cup placed right but turned 120 degrees about its axis (the handle on the wrong side): of its
// 36 turns about the axis, the verification chooses one within ADD's limit.
TEST(RevolutionAxis, TurnsAboutTheAxisRecoverACupsTurn) {
  const ObjectModel cup = synth::bundledObject(1).model;
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  const Eigen::Vector3d centre(40, 30, 750);
  const Rigid3d truth = poseAt(cup, awkwardRotation(), centre);
  const Modalities scene = frameOf({{&cup, truth}, {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, centre.z() + 150})}});
  const RevolutionAxis axis = *revolutionAxisFor(cup);
  const Rigid3d start = truth * turnAbout(axis, 2.0 * M_PI / 3.0);
  const std::vector<Eigen::Vector3f> points = eval::evaluationPoints(cup);
  const double limit = 0.15 * cup.diameter();
  EXPECT_GT(eval::addError(points, start, truth), 3.0 * limit);
  std::vector<Rigid3d> candidates = {start};
  for (int t = 1; t < 36; ++t) candidates.push_back(start * turnAbout(axis, 2.0 * M_PI * t / 36));
  EXPECT_LT(eval::addError(points, chosenAmong(cup, candidates, scene), truth), 0.5 * limit);
}

TEST(PrincipalQuarterTurns, TurnAboutTheBoxCentreAndRecoverACartonsQuarterTurn) {
  const ObjectModel carton = synth::bundledObject(2).model;
  const std::vector<Rigid3d> turns = principalQuarterTurns(carton);
  ASSERT_EQ(turns.size(), 9u);
  const Eigen::Vector3d box_centre = carton.bboxCentre().cast<double>();
  bool about_long_axis = false;
  for (size_t i = 0; i < turns.size(); ++i) {
    EXPECT_LT((turns[i] * box_centre - box_centre).norm(), 1e-9);
    EXPECT_NEAR(Eigen::AngleAxisd(turns[i].rotation).angle(), (i % 3 == 1 ? 1.0 : 0.5) * M_PI, 1e-9);
    about_long_axis |= std::abs(Eigen::AngleAxisd(turns[i].rotation).axis().z()) > 0.999;
  }
  EXPECT_TRUE(about_long_axis);  // the carton's long axis is model z
  // The carton placed right but a quarter turn off about its long axis (its square section looks
  // the same): among the turns, the verification chooses the truth (gable, label and cap).
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  const Eigen::Vector3d centre(-60, 20, 800);
  const Rigid3d truth = poseAt(carton, awkwardRotation(), centre);
  const Modalities scene = frameOf({{&carton, truth}, {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, centre.z() + 150})}});
  RevolutionAxis long_axis;
  long_axis.point = box_centre;
  const Rigid3d start = truth * turnAbout(long_axis, 0.5 * M_PI);
  const std::vector<Eigen::Vector3f> points = eval::evaluationPoints(carton);
  EXPECT_GT(eval::addError(points, start, truth), 30.0);
  std::vector<Rigid3d> candidates = {start};
  for (const Rigid3d& turn : turns) candidates.push_back(start * turn);
  EXPECT_LT(eval::addError(points, chosenAmong(carton, candidates, scene), truth), 3.0);
}

// The detector with the turns: a cup alone in front of a wall, its handle in view, found by a
// small forest (level-1 views, 2 trees) and verified; with the turns about its axis the best
// hypothesis has the cup's turn (ADD within 0.1 x the diameter; measured 0.9 mm, 61 mm without
// the turns), with or without them the place.
TEST(DetectorTurns, TheCupsTurnIsRightWithTheTurnsAboutItsAxis) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const Forest forest = test::smallForest(cup, 1);
  static const ObjectModel wall = test::makeBox(2000, 2000, 10);
  const Eigen::Vector3d centre(40, 30, 750);
  const Rigid3d truth = poseAt(cup, awkwardRotation(), centre);
  const Modalities scene = frameOf({{&cup, truth}, {&wall, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, centre.z() + 150})}});
  const std::vector<Eigen::Vector3f> points = eval::evaluationPoints(cup);
  DetectorOptions options;
  options.descent.in_plane_search = 1;  // the paper's single roll: what this test was written for
  options.localisation.max_hypotheses = 10;
  options.latent.iterations = 0;
  options.localisation.max_hypotheses = 3;
  options.keep_trace = false;
  auto best = [&](int axis_turns) {
    options.turns.axis_turns = axis_turns;
    const DetectionResult r = detect(forest, scene, kCamera, options, &cup);
    EXPECT_FALSE(r.hypotheses.empty());
    return r.hypotheses.empty() ? Rigid3d() : r.hypotheses.front().cam_from_model;
  };
  const Rigid3d with_turns = best(36), without = best(0);
  const double add_with = eval::addError(points, with_turns, truth), add_without = eval::addError(points, without, truth);
  std::printf("cup ADD with the axis turns %.1f mm, without %.1f mm\n", add_with, add_without);
  EXPECT_LT(add_with, 0.1 * cup.diameter());
  // The place: the axis where it should be either way (the box centre, 12.5 mm off the axis,
  // moves with the turn).
  const Eigen::Vector3d on_axis = revolutionAxisFor(cup)->point;
  EXPECT_LT((with_turns * on_axis - truth * on_axis).norm(), 15.0);
  EXPECT_LT((without * on_axis - truth * on_axis).norm(), 15.0);
  options.turns.axis_turns = 361;
  EXPECT_NE(options.validate().find("turns.axis_turns"), std::string::npos);
}

}  // namespace lchf::detector
