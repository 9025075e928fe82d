#pragma once
// Beyond the paper: background priors for the forest's leaves.
//
// LCHF trains on object patches only and starts every leaf at p_fg = 1 (Sec. 3.2); the latent-
// class iterations are its only way to learn what background looks like. With LINEMOD's
// features a flat, untextured patch of a bin's wall or a table (no gradients, one normal) is
// the same as a patch of a box's face, so a carton's forest votes all over a bin's walls: in a
// frame of the bin-picking set the walls' votes outshine the cartons', the peaks go there, and
// the iterations, labelling patches around those peaks as foreground, reinforce them.
//
// Hough forests proper (Gall and Lempitsky) learn from negative patches. Here they come from
// generic surroundings rendered without any object of interest (synth::generateBackgroundFrames:
// bins, tables, distractor shapes, never a test frame): each leaf's prior is the likelihood
// ratio of the object's training patches to those background patches reaching it, capped at 1,
//   prior = min(1, (n_object / N_object) / (n_background / N_background)),
// so leaves the object reaches at least as often as the background keep the paper's p_fg = 1
// (the scores of an uncluttered detection do not change) and leaves that mostly see background
// start low. The iterations then start from these priors instead of 1.
#include <vector>

#include "lchf/forest.h"
#include "synth/scene_generator.h"
#include "util/progress.h"

namespace lchf::detector {

struct BackgroundPriorOptions {
  int stride_px = 6;  // background patch centres every n pixels (the detector's default stride)
  // Each frame also goes down the trees with the templates turned by eighths of a turn, as the
  // in-plane search uses them (a turned background is a background too).
  int turns = 8;      // 1, 2, 4 or 8
};

// Sets every leaf's background_prior and forest->background_frames from `frames` (colour and
// depth through the forest's own modalities). Frames without depth add nothing; with no
// background patch at all the priors stay 1. Throws Cancelled when `progress` asks to stop.
void learnBackgroundPriors(Forest* forest, const std::vector<synth::BackgroundFrame>& frames,
                           const BackgroundPriorOptions& options = {}, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
