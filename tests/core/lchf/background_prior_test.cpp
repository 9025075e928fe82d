// Background frames, leaf colours and the leaves' background priors (beyond the paper).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include "lchf/background_prior.h"
#include "lchf/leaf_colour.h"
#include "lchf/train_object.h"
#include "synth/bundled_objects.h"
#include "synth/scene_generator.h"

namespace lchf::detector {
namespace {

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

// A small forest of a bundled object with priors from `frames` background frames: level-1
// views, 2 trees, coarse stride (seconds, also under the sanitisers).
Forest smallForestWithPriors(int obj_id, int frames) {
  TrainRequest request;
  request.obj_id = obj_id;
  request.training.viewpoints.level = 1;
  request.training.patch_stride_px = 12;
  request.forest.trees = 2;
  request.background_frames = frames;
  return trainObjectForest(synth::bundledObject(obj_id).model, request);
}

// Per leaf, weighted by its training patches: the median colour-mismatch vote factor.
double medianMismatchFactor(const Forest& forest) {
  std::vector<double> factors;
  for (const Tree& t : forest.trees)
    for (const Leaf& l : t.leaves)
      for (size_t i = 0; i < l.patch_indices.size(); ++i) factors.push_back(l.colour_mismatch_prior / l.background_prior);
  std::nth_element(factors.begin(), factors.begin() + factors.size() / 2, factors.end());
  return factors[factors.size() / 2];
}

}  // namespace

TEST(BackgroundFrames, HaveDepthAndColourAndAreDeterministic) {
  synth::BackgroundFrameOptions options;
  options.frames = 5;
  const auto five = synth::generateBackgroundFrames(options);
  ASSERT_EQ(five.size(), 5u);
  for (const synth::BackgroundFrame& f : five) {
    EXPECT_EQ(f.colour.type(), CV_8UC3);
    EXPECT_EQ(f.depth_mm.type(), CV_32F);
    EXPECT_EQ(f.colour.size(), cv::Size(640, 480));
    EXPECT_GT(cv::countNonZero(f.depth_mm > 0), static_cast<int>(f.depth_mm.total() / 2));
  }
  // The first frames do not depend on how many were asked for; another seed gives others.
  options.frames = 3;
  const auto three = synth::generateBackgroundFrames(options);
  ASSERT_EQ(three.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(sameImage(three[i].colour, five[i].colour)) << i;
    EXPECT_TRUE(sameImage(three[i].depth_mm, five[i].depth_mm)) << i;
  }
  EXPECT_FALSE(sameImage(five[0].colour, five[4].colour));  // frame 4 is the next scene's (a table)
  options.seed = 8;
  EXPECT_FALSE(sameImage(synth::generateBackgroundFrames(options)[0].colour, five[0].colour));
  options.frames = 0;
  EXPECT_TRUE(synth::generateBackgroundFrames(options).empty());
  options.frames = -1;
  EXPECT_THROW(synth::generateBackgroundFrames(options), std::invalid_argument);
}

TEST(LeafColour, ChromaCellsIgnoreBrightnessAndSeparateColours) {
  const cv::Vec3b orange(30, 170, 250), grey_blue(130, 110, 90);  // BGR: the carton, the bin
  EXPECT_EQ(chromaCell(orange), chromaCell(cv::Vec3b(15, 85, 125)));  // half as bright
  EXPECT_NE(chromaCell(orange), chromaCell(grey_blue));
  EXPECT_EQ(chromaCell(cv::Vec3b(10, 20, 15)), -1);  // too dark to tell
  ChromaCells cells{};
  EXPECT_TRUE(chromaCellsEmpty(cells));
  addChromaCell(chromaCell(orange), &cells);
  EXPECT_FALSE(chromaCellsEmpty(cells));
  EXPECT_TRUE(hasChromaCell(cells, chromaCell(orange)));
  EXPECT_FALSE(hasChromaCell(cells, chromaCell(grey_blue)));
  // The neighbours are in (noise), two cells away is not.
  const int c = chromaCell(orange);
  EXPECT_TRUE(hasChromaCell(cells, c + 1));
  EXPECT_TRUE(hasChromaCell(cells, c - kChromaGrid));
  EXPECT_FALSE(hasChromaCell(cells, c + 2));
  addChromaCell(-1, &cells);  // a dark pixel adds nothing
  int bits = 0;
  for (uint64_t w : cells) bits += std::popcount(w);
  EXPECT_EQ(bits, 9);
}

// The carton is orange, which no bin, table or distractor is: its leaves' colour mismatch cuts
// a vote many times. The cup is white and red, which the grey bin resembles: a mismatch says
// less. Both learnt from the same background frames; without them every prior is 1.
TEST(LeafPriors, ColourCountsAsMuchAsTheBackgroundFramesSay) {
  const Forest carton = smallForestWithPriors(2, 6);
  const Forest cup = smallForestWithPriors(1, 6);
  EXPECT_EQ(carton.background_frames, 6);
  long below_half = 0, leaves = 0;
  for (const Forest* f : {&carton, &cup}) {
    for (const Tree& t : f->trees) {
      for (const Leaf& l : t.leaves) {
        EXPECT_FALSE(chromaCellsEmpty(l.chroma_cells));
        EXPECT_GE(l.background_prior, 0.0f);
        EXPECT_LE(l.background_prior, 1.0f);
        EXPECT_LE(l.colour_mismatch_prior, l.background_prior);
        below_half += l.background_prior < 0.5f, ++leaves;
      }
    }
  }
  EXPECT_GT(below_half, leaves / 20);  // the background reaches some leaves far more than the object
  const double carton_factor = medianMismatchFactor(carton), cup_factor = medianMismatchFactor(cup);
  std::printf("median colour-mismatch factor: carton %.3f, cup %.3f\n", carton_factor, cup_factor);
  EXPECT_LT(carton_factor, 0.1);
  EXPECT_GT(cup_factor, 2.0 * carton_factor);
  const Forest plain = smallForestWithPriors(2, 0);
  EXPECT_EQ(plain.background_frames, 0);
  for (const Tree& t : plain.trees) {
    for (const Leaf& l : t.leaves) {
      EXPECT_EQ(l.background_prior, 1.0f);
      EXPECT_EQ(l.colour_mismatch_prior, 1.0f);
    }
  }
  TrainRequest bad;
  bad.obj_id = 2;
  bad.background_frames = -1;
  EXPECT_NE(bad.validate().find("background_frames"), std::string::npos);
}

}  // namespace lchf::detector
