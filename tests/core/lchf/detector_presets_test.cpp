#include "lchf/detector_presets.h"

#include <gtest/gtest.h>

namespace lchf::detector {

TEST(DetectorPresets, EveryPresetValidatesAndTheDefaultIsAccurate) {
  ASSERT_EQ(detectorPresetNames(), (std::vector<std::string>{"accurate", "fast", "paper"}));
  for (const std::string& name : detectorPresetNames()) {
    EXPECT_EQ(detectorPreset(name).validate(), "") << name;
    EXPECT_FALSE(detectorPresetSummary(name).empty());
  }
  const DetectorOptions defaults, accurate = detectorPreset("accurate");
  EXPECT_EQ(accurate.in_plane_search, defaults.in_plane_search);
  EXPECT_EQ(accurate.max_hypotheses, defaults.max_hypotheses);
  EXPECT_EQ(accurate.iterations, defaults.iterations);
  EXPECT_EQ(accurate.pose_search, defaults.pose_search);
  EXPECT_EQ(accurate.background_prior, defaults.background_prior);
  // What the real-like measurements chose (docs/results/real-like).
  EXPECT_EQ(accurate.in_plane_search, 8);
  EXPECT_EQ(accurate.max_hypotheses, 20);
  EXPECT_EQ(accurate.iterations, 0);
  EXPECT_GT(accurate.pose_search, 0);
  EXPECT_GT(accurate.explain_away_passes, 0);
  EXPECT_TRUE(accurate.background_prior);
  EXPECT_TRUE(accurate.silhouette_scoring);  // the false positives on real clutter
  EXPECT_THROW(detectorPreset("quick"), std::invalid_argument);
}

TEST(DetectorPresets, PaperIsThePapersOwnPipeline) {
  const DetectorOptions paper = detectorPreset("paper");
  EXPECT_EQ(paper.verify_rotations, 0);  // votes only
  EXPECT_EQ(paper.pose_search, 0);
  EXPECT_EQ(paper.explain_away_passes, 0);
  EXPECT_FALSE(paper.background_prior);  // p_fg = 1
  EXPECT_EQ(paper.foreground_update_rate, 1.0);  // Eq. 9 undamped
  EXPECT_EQ(paper.in_plane_search, 1);
  EXPECT_EQ(paper.iterations, 10);
  EXPECT_FALSE(paper.silhouette_scoring);
}

TEST(DetectorPresets, FastCutsTheCostlyStages) {
  const DetectorOptions fast = detectorPreset("fast"), accurate = detectorPreset("accurate");
  EXPECT_LE(fast.in_plane_search, accurate.in_plane_search);
  EXPECT_LE(fast.max_hypotheses, accurate.max_hypotheses);
  EXPECT_EQ(fast.in_plane_search, 1);
  EXPECT_EQ(fast.explain_away_passes, 0);
  EXPECT_EQ(fast.axis_turns, 0);
  EXPECT_GT(fast.pose_search, 0);  // without it, objects at any rotation were hardly found
  EXPECT_GT(fast.verify_rotations, 0);
  EXPECT_TRUE(fast.silhouette_scoring);
  EXPECT_EQ(fast.iterations, 0);
}

}  // namespace lchf::detector
