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
  EXPECT_EQ(accurate.descent.in_plane_search, defaults.descent.in_plane_search);
  EXPECT_EQ(accurate.localisation.max_hypotheses, defaults.localisation.max_hypotheses);
  EXPECT_EQ(accurate.latent.iterations, defaults.latent.iterations);
  EXPECT_EQ(accurate.search.pose_search, defaults.search.pose_search);
  EXPECT_EQ(accurate.latent.background_prior, defaults.latent.background_prior);
  // What the real-like measurements chose (docs/results/real-like).
  EXPECT_EQ(accurate.descent.in_plane_search, 8);
  EXPECT_EQ(accurate.localisation.max_hypotheses, 20);
  EXPECT_EQ(accurate.latent.iterations, 0);
  EXPECT_GT(accurate.search.pose_search, 0);
  EXPECT_GT(accurate.explain_away.explain_away_passes, 0);
  EXPECT_TRUE(accurate.latent.background_prior);
  EXPECT_TRUE(accurate.verification.silhouette_scoring);  // the false positives on real clutter
  EXPECT_THROW(detectorPreset("quick"), std::invalid_argument);
}

TEST(DetectorPresets, PaperIsThePapersOwnPipeline) {
  const DetectorOptions paper = detectorPreset("paper");
  EXPECT_EQ(paper.verification.verify_rotations, 0);  // votes only
  EXPECT_EQ(paper.search.pose_search, 0);
  EXPECT_EQ(paper.explain_away.explain_away_passes, 0);
  EXPECT_FALSE(paper.latent.background_prior);  // p_fg = 1
  EXPECT_EQ(paper.latent.foreground_update_rate, 1.0);  // Eq. 9 undamped
  EXPECT_EQ(paper.descent.in_plane_search, 1);
  EXPECT_EQ(paper.latent.iterations, 10);
  EXPECT_FALSE(paper.verification.silhouette_scoring);
}

TEST(DetectorPresets, FastCutsTheCostlyStages) {
  const DetectorOptions fast = detectorPreset("fast"), accurate = detectorPreset("accurate");
  EXPECT_LE(fast.descent.in_plane_search, accurate.descent.in_plane_search);
  EXPECT_LE(fast.localisation.max_hypotheses, accurate.localisation.max_hypotheses);
  EXPECT_EQ(fast.descent.in_plane_search, 2);
  EXPECT_EQ(fast.explain_away.explain_away_passes, 0);
  EXPECT_EQ(fast.turns.axis_turns, 0);
  EXPECT_GT(fast.search.pose_search, 0);  // without it, objects at any rotation were hardly found
  EXPECT_GT(fast.verification.verify_rotations, 0);
  EXPECT_TRUE(fast.verification.silhouette_scoring);
  EXPECT_EQ(fast.latent.iterations, 0);
  EXPECT_LT(fast.search.pose_search_rolls, accurate.search.pose_search_rolls);
  EXPECT_GT(fast.search.merge_peaks_within, accurate.search.merge_peaks_within);
  EXPECT_GT(fast.descent.trees, 0);  // some of the trees
  EXPECT_EQ(accurate.descent.trees, 0);  // every tree
  EXPECT_EQ(fast.validate(), "");
}

}  // namespace lchf::detector
