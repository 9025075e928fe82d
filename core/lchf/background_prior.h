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
// leaf_colour.h) or not. With equal class priors the leaf's prior is odds / (1 + odds),
//   odds = (n_object / N_object) / ((n_background + 1) / N_background),
// the one background patch added keeping a leaf the frames never reached from being certain
// object; and a patch whose colour mismatches votes with that prior times the colour's
// likelihood ratio against a match (naive Bayes, for the tree as a whole; per leaf the counts
// are too few),
//   factor = [P(mismatch | object) / P(mismatch | background)] / [P(match | object) / P(match | background)],
// where P(mismatch | object) is the tree's rate of colour mismatches among the training patches
// it did not train on (their own leaf's colours are theirs by construction) and
// P(mismatch | background) its rate over the background patches. The factor is applied to the
// vote, not folded into a posterior: a leaf the background frames happened to miss would
// otherwise be deaf to colour. Colour then counts as much as the data says: for an object whose
// colour no bin, table or distractor has (the orange carton) the factor is small and a mismatch
// all but cancels a vote; for one the background resembles (the white and red cup, like the grey
// bins) a mismatch costs far less (docs/detector.md, "Tried and measured").
#include <vector>

#include "geometry/rgbd_frame.h"
#include "lchf/forest.h"
#include "lchf/training_data.h"
#include "util/progress.h"

namespace lchf::detector {

struct BackgroundPriorOptions {
  int stride_px = 6;  // background patch centres every n pixels (the detector's default stride)
  // Each frame goes down the trees with the templates turned by eighths of a turn, as the
  // in-plane search uses them (a turned background is a background too): this many of the 8
  // turns per frame, the next ones for the next frame.
  int turns_per_frame = 2;  // 1 to 8
};

// Learns every leaf's chroma cells from `data` (the forest's own training data), then its two
// priors and forest->background_frames from `frames` (colour and depth through the forest's own
// modalities). With no background patch at all the priors stay 1. Throws Cancelled when
// `progress` asks to stop.
void learnLeafPriors(Forest* forest, const TrainingData& data, const std::vector<RgbdFrame>& frames,
                     const BackgroundPriorOptions& options = {}, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
