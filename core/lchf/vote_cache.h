#pragma once
// The detector's votes (LCHF Sec. 3.2, Eq. 6-7), computed once per frame and weighted per round
// (internal to lchf/detector.cpp). The in-plane search's (patch, turn) pairs are "virtual
// patches" v = turn x P + patch: each reaches its own leaves and casts its own votes.
#include <Eigen/Geometry>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "lchf/forest.h"
#include "lchf/votes.h"

namespace lchf::detector::detail {

// A patch centre of the frame: where it is and the frame of its viewing ray.
struct TestPatch {
  cv::Point pixel;
  Eigen::Vector3f point;   // camera frame
  Eigen::Quaternionf ray;  // ray frame
  int chroma_cell = -1;    // of the centre pixel (lchf/leaf_colour.h), -1 when too dark
};

// What the votes are cast from.
struct VoteSources {
  const Forest& forest;
  const std::vector<TestPatch>& patches;
  const std::vector<int>& leaves;                // [virtual patch x trees + tree]
  const std::vector<Eigen::Quaternionf>& turns;  // [turn]: about the ray
  const Intrinsics& k;
  cv::Size image;
  bool background_prior;  // DetectorOptions::latent.background_prior: colour mismatches vote with the leaf's prior
};

// Every (virtual patch, tree, leaf mode) vote's centre, rotation and pixel, into `cache`. Votes
// whose centre falls behind the camera or outside the image are dropped here, once. Each tree's
// votes are grouped by in-plane turn and image row: a round's accumulation into each turn's map
// then walks the map in order (random pixels per vote made it the slowest part), and gathering
// the votes near a peak reads only its turn's rows around it. The cache's vectors are resized,
// not reassigned, so they keep the capacity of the thread's previous detection (Workspace).
void cacheVotes(const VoteSources& sources, VoteCache* cache);

// How a frame's votes map to its vote maps: P patches, their turns, the image, the smoothing.
struct VoteLayout {
  size_t patches = 0;  // P: virtual patch v is patch v % P under turn v / P
  int turns = 1;
  cv::Size image;
  double vote_sigma_px = 0.0;  // DetectorOptions::localisation.vote_sigma_px
};

// The round's weights of the voting trees' votes (p_fg of the leaf x the mode's weight,
// averaged over the trees: Eq. 6-7) and the 2D vote maps, one per turn: each turn is its own
// Hough space (pooled, the object's own patches voting under wrong turns bias the peak of the
// right one).
void castVotes(const std::vector<std::vector<float>>& p_fg, const std::vector<int>& voting, const VoteLayout& layout,
               VoteCache* cache, VoteMaps* maps);

// The maps from the voting trees' current weights (after castVotes, or after weights changed).
// Only the mass is smoothed: a peak's depth is read from the raw sums around it.
void accumulateVotes(const VoteCache& cache, const std::vector<int>& voting, const VoteLayout& layout, VoteMaps* maps);

}  // namespace lchf::detector::detail
