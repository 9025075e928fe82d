#include "lchf/forest.h"

#include <gtest/gtest.h>

#include <random>

#include "lchf/detector.h"
#include "lchf/forest_io.h"
#include "synth/bundled_objects.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::detector {
namespace {

TrainingPatch patchWith(const Eigen::Vector3f& offset, double angle_z) {
  TrainingPatch p;
  p.offset_in_ray = offset;
  p.rotation_in_ray = Eigen::Quaternionf(Eigen::AngleAxisf(static_cast<float>(angle_z), Eigen::Vector3f::UnitZ()));
  return p;
}

// The small training setup of the tests below: the bundled cup from level-0 views.
TrainingDataOptions cupDataOptions() {
  TrainingDataOptions data_options;
  data_options.viewpoints.level = 0;
  data_options.patch_stride_px = 12;
  return data_options;
}

PatchOptions cupPatch(const ObjectModel& cup) {
  PatchOptions patch;
  patch.side_mm = 2.0 / 3.0 * cup.bboxSize().maxCoeff();
  return patch;
}

// A small forest trained on the bundled cup, shared by the tests below (trained once).
const Forest& smallForest() {
  static const Forest forest = [] {
    const ObjectModel cup = synth::bundledObject(1).model;
    const PatchOptions patch = cupPatch(cup);
    const TrainingData data = buildTrainingData(cup, cupDataOptions(), patch);
    ForestOptions options;
    options.trees = 2;
    options.max_depth = 6;
    options.candidate_templates = 5;
    return trainForest(cup, 1, data, options, patch, 2.0 / 3.0);
  }();
  return forest;
}

}  // namespace

TEST(Forest, GainPrefersTheSplitThatSeparatesClusters) {
  // Two offset clusters, 100 mm apart: the split that separates them gains the most.
  std::vector<TrainingPatch> a, b;
  for (int i = 0; i < 10; ++i) a.push_back(patchWith({float(i % 3), 0, 0}, 0.1));
  for (int i = 0; i < 10; ++i) b.push_back(patchWith({100.0f + float(i % 3), 0, 0}, 0.1));
  std::vector<const TrainingPatch*> left, right, mixed_left, mixed_right;
  for (auto& p : a) left.push_back(&p);
  for (auto& p : b) right.push_back(&p);
  for (int i = 0; i < 10; ++i) (i < 5 ? mixed_left : mixed_right).push_back(&a[i]);
  for (int i = 0; i < 10; ++i) (i < 5 ? mixed_left : mixed_right).push_back(&b[i]);
  const double clean = splitGain(left, right, GainMeasure::kOffset);
  const double mixed = splitGain(mixed_left, mixed_right, GainMeasure::kOffset);
  EXPECT_NEAR(clean, 20 * 50.0 * 50.0, 20 * 50.0 * 50.0 * 0.01);  // the between-cluster variance
  EXPECT_LT(mixed, 0.01 * clean);
  // The rotation measure sees no difference: both clusters share one rotation.
  EXPECT_NEAR(splitGain(left, right, GainMeasure::kRotation), 0.0, 1e-6);
  // Two rotation clusters: the rotation measure separates them, the offset one does not care.
  std::vector<TrainingPatch> r0, r1;
  for (int i = 0; i < 8; ++i) r0.push_back(patchWith({0, 0, 0}, 0.0)), r1.push_back(patchWith({0, 0, 0}, 2.0));
  std::vector<const TrainingPatch*> rl, rr;
  for (auto& p : r0) rl.push_back(&p);
  for (auto& p : r1) rr.push_back(&p);
  EXPECT_GT(splitGain(rl, rr, GainMeasure::kRotation), 1.0);
  EXPECT_NEAR(splitGain(rl, rr, GainMeasure::kOffset), 0.0, 1e-9);
}

TEST(Forest, MeanShiftFindsKnownModes) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 2.0f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 60; ++i) points.emplace_back(10 + n(rng), -5 + n(rng), n(rng));
  for (int i = 0; i < 30; ++i) points.emplace_back(80 + n(rng), 40 + n(rng), 20 + n(rng));
  const auto modes = meanShiftModes(points, 6.0, 5);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_LT((modes[0].centre - Eigen::Vector3f(10, -5, 0)).norm(), 1.0f);
  EXPECT_LT((modes[1].centre - Eigen::Vector3f(80, 40, 20)).norm(), 1.5f);
  EXPECT_EQ(modes[0].members.size(), 60u);
  EXPECT_EQ(modes[1].members.size(), 30u);
}

TEST(Forest, LeafForegroundUpdateIsTheForegroundFraction) {
  // Five patches: leaves 0, 0, 1, 1, 1; labels fg, bg, fg, fg, bg. Leaf 2 is reached by none.
  std::vector<float> p_fg = {1.0f, 1.0f, 1.0f};
  updateLeafForegroundProbabilities({0, 0, 1, 1, 1}, {1, 0, 1, 1, 0}, &p_fg);
  EXPECT_FLOAT_EQ(p_fg[0], 0.5f);
  EXPECT_FLOAT_EQ(p_fg[1], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(p_fg[2], 1.0f);  // unchanged
  // Damped: halfway from the old value to the fraction.
  std::vector<float> damped = {1.0f, 0.0f, 0.5f};
  updateLeafForegroundProbabilities({0, 0, 1, 1, 1}, {1, 0, 1, 1, 0}, &damped, 0.5);
  EXPECT_FLOAT_EQ(damped[0], 0.75f);
  EXPECT_FLOAT_EQ(damped[1], 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(damped[2], 0.5f);
}

TEST(Forest, TrainingIsDeterministicAndLeavesStartAllForeground) {
  const Forest& forest = smallForest();
  ASSERT_EQ(forest.trees.size(), 2u);
  for (const Tree& t : forest.trees) {
    EXPECT_GT(t.leaves.size(), 4u);
    long patches = 0;
    for (const Leaf& l : t.leaves) {
      patches += static_cast<long>(l.patch_indices.size());
      EXPECT_FALSE(l.modes.empty());
    }
    EXPECT_EQ(patches, static_cast<long>(forest.training_patches * forest.options.tree_subset_fraction));
  }
  // Same seed, same bytes.
  test::TempDir dir;
  saveForest(dir / "a.lchf", forest);
  const ObjectModel cup = synth::bundledObject(1).model;
  const TrainingData data = buildTrainingData(cup, cupDataOptions(), forest.patch);
  Forest again = trainForest(cup, 1, data, forest.options, forest.patch, forest.patch_fraction);
  saveForest(dir / "b.lchf", again);
  EXPECT_EQ(readFile(dir / "a.lchf"), readFile(dir / "b.lchf"));
}

TEST(TrainingData, SimulatedSensorGivesNoisyDepthDeterministically) {
  const ObjectModel cup = synth::bundledObject(1).model;
  const TrainingDataOptions clean = cupDataOptions();
  const PatchOptions patch = cupPatch(cup);
  TrainingDataOptions sensed = clean;
  sensed.simulate_sensor = true;
  const TrainingData a = buildTrainingData(cup, clean, patch);
  const TrainingData b = buildTrainingData(cup, sensed, patch);
  const TrainingData c = buildTrainingData(cup, sensed, patch);
  ASSERT_EQ(a.views.size(), b.views.size());
  // The sensor's depth differs from the clean render (noise, quantisation, holes) ...
  const cv::Mat& da = a.views[0].modalities.depth_mm;
  const cv::Mat& db = b.views[0].modalities.depth_mm;
  cv::Mat both = (da > 0) & (db > 0);
  cv::Mat diff;
  cv::absdiff(da, db, diff);
  EXPECT_GT(cv::countNonZero((diff > 0.01) & both), cv::countNonZero(both) / 2);
  EXPECT_LT(cv::countNonZero(db > 0), cv::countNonZero(da > 0));  // dropout at edges
  // ... the patches keep their votes, and the same seed gives the same data.
  EXPECT_GT(b.patches.size(), a.patches.size() / 2);
  ASSERT_EQ(b.patches.size(), c.patches.size());
  EXPECT_EQ(b.patches[0].offset_in_ray, c.patches[0].offset_in_ray);
  EXPECT_EQ(cv::norm(b.views[0].modalities.depth_mm, c.views[0].modalities.depth_mm), 0.0);
}

TEST(ForestFile, RoundTrip) {
  test::TempDir dir;
  const Forest& forest = smallForest();
  saveForest(dir / "f.lchf", forest);
  const Forest loaded = loadForest(dir / "f.lchf");
  EXPECT_EQ(loaded.obj_id, 1);
  EXPECT_EQ(loaded.diameter_mm, forest.diameter_mm);
  EXPECT_EQ(loaded.patch.side_mm, forest.patch.side_mm);
  EXPECT_EQ(loaded.options.seed, forest.options.seed);
  ASSERT_EQ(loaded.trees.size(), forest.trees.size());
  for (size_t t = 0; t < forest.trees.size(); ++t) {
    ASSERT_EQ(loaded.trees[t].nodes.size(), forest.trees[t].nodes.size());
    for (size_t n = 0; n < forest.trees[t].nodes.size(); ++n) {
      EXPECT_EQ(loaded.trees[t].nodes[n].tau, forest.trees[t].nodes[n].tau);
      EXPECT_EQ(loaded.trees[t].nodes[n].templ.features.size(), forest.trees[t].nodes[n].templ.features.size());
    }
    ASSERT_EQ(loaded.trees[t].leaves.size(), forest.trees[t].leaves.size());
    EXPECT_EQ(loaded.trees[t].leaves[0].patch_indices, forest.trees[t].leaves[0].patch_indices);
  }
  saveForest(dir / "g.lchf", loaded);
  EXPECT_EQ(readFile(dir / "f.lchf"), readFile(dir / "g.lchf"));
  // Version 2's training fields.
  Forest sensed = forest;
  sensed.training.simulate_sensor = true;
  sensed.training.sensor_seed = 77;
  saveForest(dir / "h.lchf", sensed);
  const Forest back = loadForest(dir / "h.lchf");
  EXPECT_TRUE(back.training.simulate_sensor);
  EXPECT_EQ(back.training.sensor_seed, 77u);
  // Version 3's leaf colours and background priors.
  Forest primed = forest;
  primed.background_frames = 5;
  Leaf& leaf = primed.trees[1].leaves.back();
  addChromaCell(chromaCell(cv::Vec3b(30, 170, 250)), &leaf.chroma_cells);
  leaf.background_prior = 0.25f, leaf.colour_mismatch_prior = 0.125f;
  saveForest(dir / "p.lchf", primed);
  const Forest primed_back = loadForest(dir / "p.lchf");
  EXPECT_EQ(primed_back.background_frames, 5);
  const Leaf& leaf_back = primed_back.trees[1].leaves.back();
  EXPECT_EQ(leaf_back.chroma_cells, leaf.chroma_cells);
  EXPECT_EQ(leaf_back.background_prior, 0.25f);
  EXPECT_EQ(leaf_back.colour_mismatch_prior, 0.125f);
  EXPECT_EQ(primed_back.trees[0].leaves[0].background_prior, 1.0f);  // untouched leaves keep the paper's p_fg
}

// The forest files' checksum is the standard CRC-32 (files written before it moved to zlib's
// must still read): its check value, the empty input, and a long one against a bytewise
// reference, across zlib's chunk boundaries.
TEST(ForestFile, ChecksumIsTheStandardCrc32) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
  std::string bytes(100003, '\0');
  std::mt19937 random(5);
  for (char& c : bytes) c = static_cast<char>(random());
  uint32_t reference = 0xFFFFFFFFu;
  for (char c : bytes) {
    reference ^= static_cast<uint8_t>(c);
    for (int k = 0; k < 8; ++k) reference = (reference & 1) ? 0xEDB88320u ^ (reference >> 1) : reference >> 1;
  }
  EXPECT_EQ(crc32(bytes.data(), bytes.size()), reference ^ 0xFFFFFFFFu);
}

TEST(ForestFile, BadFilesAreClearErrors) {
  test::TempDir dir;
  saveForest(dir / "f.lchf", smallForest());
  const std::string bytes = readFile(dir / "f.lchf");
  EXPECT_DATA_ERROR(loadForest(dir / "missing.lchf"), ErrorKind::kMissingFile, "missing.lchf");
  test::writeText(dir / "truncated.lchf", bytes.substr(0, bytes.size() / 2));
  EXPECT_DATA_ERROR(loadForest(dir / "truncated.lchf"), ErrorKind::kUnreadable, "truncated");
  test::writeText(dir / "tiny.lchf", bytes.substr(0, 10));
  EXPECT_DATA_ERROR(loadForest(dir / "tiny.lchf"), ErrorKind::kUnreadable, "tiny.lchf");
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x5A;
  test::writeText(dir / "corrupt.lchf", corrupt);
  EXPECT_DATA_ERROR(loadForest(dir / "corrupt.lchf"), ErrorKind::kUnreadable, "checksum");
  test::writeText(dir / "foreign.lchf", "PK\x03\x04 this is a zip file, not a forest at all.......");
  EXPECT_DATA_ERROR(loadForest(dir / "foreign.lchf"), ErrorKind::kUnreadable, "not an LCHF forest");
  std::string newer = bytes;
  newer[8] = static_cast<char>(kForestFormatVersion + 1);
  test::writeText(dir / "newer.lchf", newer);
  EXPECT_DATA_ERROR(loadForest(dir / "newer.lchf"), ErrorKind::kUnreadable, "newer");
}

}  // namespace lchf::detector
