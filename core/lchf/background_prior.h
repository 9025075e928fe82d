#pragma once
// Beyond the paper: background priors for the forest's leaves, with colour.
//
// LCHF trains on object patches only and starts every leaf at p_fg = 1 (Sec. 3.2); the latent-
// class iterations are its only way to learn what background looks like. With LINEMOD's
// features a flat, untextured patch of a bin's wall or a table (no gradients, one normal) is
// the same as a patch of a box's face, so a carton's forest voted all over a bin's walls: in a
// frame of the bin-picking set the walls' votes outshone the cartons', the peaks went there,
// and the iterations, labelling patches around those peaks foreground, reinforced them.
//
// Hough forests proper (Gall and Lempitsky) learn from negative patches. Here they come from
// generic surroundings rendered without any object of interest (synth::generateBackgroundFrames:
// bins, tables, distractor shapes; never a test frame), and colour joins the leaf's evidence:
// a test patch either has a centre chromaticity among its leaf's training patches' (lchf/
// leaf_colour.h) or not. Naive Bayes, with equal class priors: the posterior odds of a leaf
// and colour case are the leaf's odds times the colour case's likelihood ratio,
//   odds = (n_object / N_object) / ((n_background + 1) / N_background),
//   ratio = P(case | object) / P(case | background),
// where P(mismatch | object) is the tree's rate of colour mismatches among the training
// patches it did not train on (their own leaf's colours are theirs by construction) and
// P(mismatch | background) its rate over the background patches; the one background patch
// added keeps a leaf the frames never reached from being certain object. Colour is then as
// damning as the data says: for the orange carton, whose colour no bin or table has,
// mismatches are 3% of its own patches and 68% of the background's (a mismatch cuts the odds
// 20-fold); for the white and red cup, which grey bins resemble, 13% against 19%.
#include <vector>

#include "lchf/forest.h"
#include "lchf/training_data.h"
#include "synth/scene_generator.h"
#include "util/progress.h"

namespace lchf::detector {

struct BackgroundPriorOptions {
  int stride_px = 6;  // background patch centres every n pixels (the detector's default stride)
  // Each frame also goes down the trees with the templates turned by eighths of a turn, as the
  // in-plane search uses them (a turned background is a background too): `turns` of the 8,
  // a different one for each frame in turn.
  int turns_per_frame = 2;  // 1 to 8
};

// Learns every leaf's chroma cells from `data` (the forest's own training data), then its two
// priors and forest->background_frames from `frames` (colour and depth through the forest's own
// modalities). With no background patch at all the priors stay 1. Throws Cancelled when
// `progress` asks to stop.
void learnLeafPriors(Forest* forest, const TrainingData& data, const std::vector<synth::BackgroundFrame>& frames,
                     const BackgroundPriorOptions& options = {}, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
