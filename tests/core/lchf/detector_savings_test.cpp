// The work the verification saves (issue 18): peaks merged with a stronger one nearby
// (DetectorOptions::search.merge_peaks_within), pose searches reused by explaining away's next pass
// (reuse_search_within), turns only where the depth leaves a chance (turn_min_depth_agreement)
// and vote candidates screened by the pose search's point score before any render
// (vote_candidates_rendered).
// The savings must not change what is found.
#include <gtest/gtest.h>

#include "lchf/candidate_verification.h"
#include "lchf/detector.h"
#include "lchf/modalities.h"
#include "render/rasterizer.h"
#include "synth/bundled_objects.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

using detail::PeakCandidates;

PeakCandidates peakAt(const Eigen::Vector3d& centre, int candidates) {
  PeakCandidates p;
  p.found = true;
  p.centre = centre;
  for (int c = 0; c < candidates; ++c) p.candidates.push_back({Eigen::Quaternionf::Identity(), centre, false});
  return p;
}

}  // namespace

// Strongest first: the second lies 5 mm from the first and joins it; the third, 50 mm away,
// stays; a fourth near the merged second joins the first, not the second (no longer found).
TEST(MergeNearPeaks, AWeakerPeakNearAStrongerJoinsItsCandidates) {
  std::vector<PeakCandidates> peaks = {peakAt({0, 0, 700}, 3), peakAt({5, 0, 700}, 2), peakAt({50, 0, 700}, 4),
                                       peakAt({7, 3, 702}, 1)};
  std::vector<PeakCandidates*> order;
  for (PeakCandidates& p : peaks) order.push_back(&p);
  detail::mergeNearPeaks(10.0, order);
  EXPECT_TRUE(peaks[0].found);
  EXPECT_EQ(peaks[0].candidates.size(), 6u);
  EXPECT_EQ(peaks[0].candidates[3].centre, Eigen::Vector3d(5, 0, 700));  // each keeps its own centre
  EXPECT_FALSE(peaks[1].found);
  EXPECT_TRUE(peaks[1].candidates.empty());  // not verified twice
  EXPECT_TRUE(peaks[2].found);
  EXPECT_EQ(peaks[2].candidates.size(), 4u);
  EXPECT_FALSE(peaks[3].found);
  // Off: nothing changes.
  std::vector<PeakCandidates> apart = {peakAt({0, 0, 700}, 3), peakAt({5, 0, 700}, 2)};
  std::vector<PeakCandidates*> both = {&apart[0], &apart[1]};
  detail::mergeNearPeaks(0.0, both);
  EXPECT_TRUE(apart[1].found);
  EXPECT_EQ(apart[0].candidates.size(), 3u);
}

// Two cups (near-symmetric: the axis turns apply) among four other objects on a table, with the
// verification, the pose search, the turns and explaining away: the savings do less work and
// find the same cups.
TEST(DetectorSavings, FindTheSameAsTheFullSearch) {
  const Intrinsics camera{575.0, 575.0, 319.5, 239.5, 640, 480};
  const ObjectModel cup = synth::bundledObject(1).model;
  const ObjectModel carton = synth::bundledObject(2).model;
  static const ObjectModel table = test::makeBox(2000, 2000, 10);
  const Forest forest = test::smallForest(cup, 1);
  RenderOptions render_options;
  render_options.want_colour = true;
  const ObjectModel bottle = synth::bundledObject(3).model, joystick = synth::bundledObject(4).model;
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const std::vector<Rigid3d> cups = {test::poseAt(cup, test::awkwardRotation(), {-60, 10, 700}),
                                     test::poseAt(cup, tilted, {10, 40, 720})};
  const RenderResult frame = render(camera,
                                    {{&cup, cups[0]},
                                     {&cup, cups[1]},
                                     {&carton, test::poseAt(carton, Eigen::Matrix3d::Identity(), {90, 0, 760})},
                                     {&bottle, test::poseAt(bottle, tilted, {-150, -60, 780})},
                                     {&joystick, test::poseAt(joystick, test::awkwardRotation(), {160, 90, 740})},
                                     {&table, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 900})}},
                                    render_options);
  const Modalities scene = computeModalities(frame.colour, frame.depth_mm, camera);
  DetectorOptions saving;
  saving.search.merge_peaks_within = 0.1;  // off by default; the search it saves must not change the cups found either
  saving.descent.in_plane_search = 4;
  saving.localisation.max_hypotheses = 12;
  saving.keep_trace = false;
  DetectorOptions full = saving;
  full.search.merge_peaks_within = 0.0, full.search.reuse_search_within = 0.0, full.turns.turn_min_depth_agreement = 0.0;
  full.verification.vote_candidates_rendered = 0;
  VerificationWork work;
  auto valid = [&](const DetectorOptions& o) {
    const DetectionResult r = detect(forest, scene, camera, o, &cup);
    work = r.work;
    std::vector<Hypothesis> out;
    for (const Hypothesis& h : r.hypotheses)
      if (h.valid) out.push_back(h);
    return out;
  };
  const std::vector<Hypothesis> without = valid(full);
  const VerificationWork full_work = work;
  const std::vector<Hypothesis> with = valid(saving);
  std::printf("pose searches %ld of %ld, depth renders %ld of %ld, scored %ld of %ld\n", work.pose_searches,
              full_work.pose_searches, work.depth_renders, full_work.depth_renders, work.scored_renders,
              full_work.scored_renders);
  EXPECT_LT(work.pose_searches, full_work.pose_searches);
  EXPECT_LT(work.depth_renders, full_work.depth_renders);
  // Each cup found (ADD within 10 % of the diameter) by both or by neither, and as many false
  // detections.
  auto add = [&](const Rigid3d& a, const Rigid3d& b) {
    double sum = 0.0;
    for (const Eigen::Vector3f& v : cup.vertices) sum += (a * v.cast<double>() - b * v.cast<double>()).norm();
    return sum / static_cast<double>(cup.vertices.size());
  };
  auto found = [&](const std::vector<Hypothesis>& hs, const Rigid3d& truth) {
    for (const Hypothesis& h : hs)
      if (add(h.cam_from_model, truth) < 0.1 * cup.diameter()) return true;
    return false;
  };
  ASSERT_TRUE(found(without, cups[0]) || found(without, cups[1]));
  for (const Rigid3d& truth : cups) EXPECT_EQ(found(with, truth), found(without, truth));
  EXPECT_EQ(with.size(), without.size());
}

}  // namespace lchf::detector
