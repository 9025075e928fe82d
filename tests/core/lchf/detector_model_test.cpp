// DetectorModel (lchf/detector_model.h): an object prepared once for the options that shape it
// (verification, pose search, render copy, turns); detect() refuses it for other such options.
#include "lchf/detector_model.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lchf::detector {
namespace {

TEST(DetectorModel, HoldsWhatTheOptionsNeedAndIsRefusedForOthers) {
  auto box = std::make_shared<ObjectModel>(test::makeBox(80, 60, 40));
  box->computeNormalsIfMissing();
  const auto forest = std::make_shared<const Forest>(test::smallForest(*box, 3));
  const DetectorOptions defaults;
  const DetectorModel prepared = prepareDetectorModel(forest, box, defaults);
  EXPECT_TRUE(prepared.verification);
  ASSERT_NE(prepared.search_table, nullptr);
  EXPECT_FALSE(prepared.search_table->views.empty());
  // A 12-triangle box is rendered as it is (not clustered), its back faces skipped: it is closed.
  ASSERT_NE(prepared.render_mesh, nullptr);
  EXPECT_EQ(prepared.render_mesh->faces, box->faces);
  EXPECT_EQ(prepared.render_mesh->winding, ObjectModel::Winding::kOutward);
  EXPECT_EQ(box->winding, ObjectModel::Winding::kUnknown);  // the caller's mesh is left as it was
  EXPECT_FALSE(prepared.candidate_turns.empty());  // its principal quarter turns
  EXPECT_EQ(prepared.mismatch(defaults), "");

  DetectorOptions no_search = defaults;
  no_search.search.pose_search = 0;
  EXPECT_EQ(prepared.mismatch(no_search), "search.pose_search");
  Modalities image;
  image.depth_mm = cv::Mat(48, 64, CV_32F, cv::Scalar(700.0f));
  const Intrinsics k{60.0, 60.0, 31.5, 23.5, 64, 48};
  EXPECT_THROW(detect(prepared, image, k, no_search), std::invalid_argument);
  DetectorOptions fewer_turns = defaults;
  fewer_turns.turns.quarter_turns = false;
  EXPECT_EQ(prepared.mismatch(fewer_turns), "turns.quarter_turns");
  // Options that do not shape the preparation are free to change.
  DetectorOptions other = defaults;
  other.localisation.max_hypotheses = 3;
  other.verification.min_verification = 0.7;
  EXPECT_EQ(prepared.mismatch(other), "");

  // Fewer trees: the prepared forest is a copy with the first n, the caller's is left whole, and
  // a prepared object is refused for another count.
  DetectorOptions fewer_trees = defaults;
  fewer_trees.descent.trees = 1;
  const DetectorModel one_tree = prepareDetectorModel(forest, box, fewer_trees);
  ASSERT_EQ(one_tree.forest->trees.size(), 1u);
  EXPECT_EQ(one_tree.forest->trees[0].nodes.size(), forest->trees[0].nodes.size());
  EXPECT_EQ(forest->trees.size(), 2u);
  EXPECT_EQ(one_tree.mismatch(fewer_trees), "");
  EXPECT_EQ(one_tree.mismatch(defaults), "descent.trees");
  EXPECT_EQ(prepared.mismatch(fewer_trees), "descent.trees");
  DetectorOptions more_than_there_are = defaults;
  more_than_there_are.descent.trees = 50;  // every tree: the forest itself
  const DetectorModel all_trees = prepareDetectorModel(forest, box, more_than_there_are);
  EXPECT_EQ(all_trees.forest, forest);
  EXPECT_EQ(all_trees.mismatch(defaults), "");
  EXPECT_THROW(detect(one_tree, image, k, defaults), std::invalid_argument);

  // Without a mesh there is no verification, whatever the options ask.
  const DetectorModel votes_only = prepareDetectorModel(forest, nullptr, defaults);
  EXPECT_FALSE(votes_only.verification);
  EXPECT_EQ(votes_only.search_table, nullptr);
  EXPECT_EQ(votes_only.mismatch(defaults), "");
  EXPECT_THROW(prepareDetectorModel(nullptr, box, defaults), std::invalid_argument);
  DetectorOptions bad = defaults;
  bad.descent.stride_px = 0;
  EXPECT_THROW(prepareDetectorModel(forest, box, bad), std::invalid_argument);
}

}  // namespace
}  // namespace lchf::detector
