#include "lchf/vote_cache.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "lchf/leaf_colour.h"

namespace lchf::detector::detail {
namespace {

// The vote weight of a patch whose centre's colour is not among its leaf's: the leaf's
// colour-mismatch prior relative to the prior p_fg starts from (lchf/background_prior.h).
float colourAgreement(bool background_prior, const TestPatch& p, const Leaf& leaf) {
  if (!background_prior || !chromaMismatch(leaf.chroma_cells, p.chroma_cell)) return 1.0f;
  return leaf.background_prior > 0.0f ? std::min(1.0f, leaf.colour_mismatch_prior / leaf.background_prior) : 0.0f;
}

// The pixel column or row of image coordinate `u`: std::lround's value (half away from zero)
// wherever it can fall inside an image, without the libm call std::lround stays (1 % of a
// frame's time with 8 forests); `outside` (-1) for what no image reaches (and NaN), which the
// caller drops as it drops lround's. u - trunc(u) is exact in float.
int pixelOf(float u) {
  constexpr int kOutside = -1;
  if (!(std::abs(u) < 1e8f)) return kOutside;
  const float t = std::trunc(u), f = u - t;
  return static_cast<int>(t) + (f >= 0.5f) - (f <= -0.5f);
}

}  // namespace

void cacheVotes(const VoteSources& s, VoteCache* cache) {
  const size_t trees = s.forest.trees.size();
  const size_t count = s.patches.size();
  const int turns = static_cast<int>(s.turns.size());
  const int cols = s.image.width, rows = s.image.height;  // Intrinsics may not know the size
  cache->votes.resize(trees), cache->row_starts.resize(trees), cache->weights.resize(trees);
  tbb::parallel_for(size_t(0), trees, [&](size_t t) {
    // One pass computes every vote into the thread's scratch list (kept across trees and
    // detections, so its pages are touched once per process) and counts each group's votes;
    // the votes are then copied into their group's place (a counting sort). Computing them
    // twice instead, once to count and once to place, saved the scratch list (about 10 MB per
    // tree with the in-plane search, per thread) but took longer.
    const int buckets = turns * rows;
    auto bucketOf = [&](const Vote& c) { return static_cast<int>(static_cast<size_t>(c.patch) / count) * rows + c.pixel / cols; };
    std::vector<int>& starts = cache->row_starts[t];
    starts.assign(buckets + 1, 0);
    thread_local HugePageVector<Vote> computed;
    computed.clear();
    const Tree& tree = s.forest.trees[t];
    // Room for six votes per patch and turn at once (the eight real-like LINEMOD forests cast
    // 3.5-4.0 on average on real and real-like frames, at most 5.6 for one tree; a leaf keeps up
    // to max_modes_per_leaf translation modes, each with up to as many rotations), grown by
    // doubling past that; grown from nothing instead, the list was allocated, faulted in and
    // copied four or five times over by a process's first detection (its largest buffer, 10-15
    // MB per tree with the in-plane search). Reserving costs no memory until it is written.
    // Counting the leaves' modes first, for the exact size, took 15 ms per object and frame.
    computed.reserve(6 * count * static_cast<size_t>(turns));
    for (size_t v = 0; v < count * turns; ++v) {
      const TestPatch& p = s.patches[v % count];
      const Eigen::Quaternionf frame = p.ray * s.turns[v / count];  // the ray frame, turned
      const int l = s.leaves[v * trees + t];
      const Leaf& leaf = tree.leaves[l];
      for (const VoteMode& m : leaf.modes) {
        const Eigen::Vector3f centre = p.point + frame * m.offset_in_ray;
        if (!(centre.z() > 0.0f)) continue;
        const float u = static_cast<float>(s.k.fx * centre.x() / centre.z() + s.k.cx);
        const float w = static_cast<float>(s.k.fy * centre.y() / centre.z() + s.k.cy);
        const int x = pixelOf(u), y = pixelOf(w);
        if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
        Vote& c = computed.emplace_back();
        c.patch = static_cast<int>(v);
        c.centre = centre;
        c.rotation = frame * m.rotation_in_ray;
        c.u = u, c.v = w;
        c.pixel = y * cols + x;
        c.leaf = l;
        c.mode_weight = m.weight * colourAgreement(s.background_prior, p, leaf);
        ++starts[bucketOf(c) + 1];
      }
    }
    for (int b = 0; b < buckets; ++b) starts[b + 1] += starts[b];
    std::vector<int> next(starts.begin(), starts.end() - 1);
    HugePageVector<Vote>& grouped = cache->votes[t];
    grouped.resize(computed.size());
    for (const Vote& c : computed) grouped[next[bucketOf(c)]++] = c;
    cache->weights[t].assign(grouped.size(), 0.0f);
  });
}

void castVotes(const std::vector<std::vector<float>>& p_fg, const std::vector<int>& voting, const VoteLayout& layout,
               VoteCache* cache, VoteMaps* maps) {
  const float per_tree = 1.0f / static_cast<float>(voting.size());
  tbb::parallel_for(size_t(0), voting.size(), [&](size_t n) {  // each tree's weights its own
    const int t = voting[n];
    const std::vector<float>& leaf_p_fg = p_fg[t];
    const HugePageVector<Vote>& votes = cache->votes[t];
    std::vector<float>& weights = cache->weights[t];
    for (size_t i = 0; i < votes.size(); ++i) weights[i] = leaf_p_fg[votes[i].leaf] * votes[i].mode_weight * per_tree;
  });
  accumulateVotes(*cache, voting, layout, maps);
}

void accumulateVotes(const VoteCache& cache, const std::vector<int>& voting, const VoteLayout& layout, VoteMaps* maps) {
  const int turns = layout.turns;
  std::vector<float*> mass(turns), depth(turns);
  maps->raw.resize(turns), maps->depth.resize(turns), maps->mass.resize(turns);
  for (int r = 0; r < turns; ++r) {
    // create() keeps the buffers of the last round (and detection) when the size matches.
    maps->raw[r].create(layout.image, CV_32F);
    maps->depth[r].create(layout.image, CV_32F);
    maps->raw[r].setTo(0), maps->depth[r].setTo(0);
    mass[r] = maps->raw[r].ptr<float>();
    depth[r] = maps->depth[r].ptr<float>();
  }
  // Each turn's map on its own (in parallel): a tree's votes are grouped by turn, so a turn's
  // votes are one range of each tree's, added tree by tree in the same order as one pass over
  // all votes would (the same sums, bit for bit).
  const int rows = layout.image.height;
  tbb::parallel_for(0, turns, [&](int r) {
    for (int t : voting) {
      const HugePageVector<Vote>& votes = cache.votes[t];
      const std::vector<float>& weights = cache.weights[t];
      const std::vector<int>& starts = cache.row_starts[t];
      for (int i = starts[r * rows]; i < starts[(r + 1) * rows]; ++i) {
        const Vote& c = votes[i];
        mass[r][c.pixel] += weights[i];
        depth[r][c.pixel] += weights[i] * c.centre.z();
      }
    }
    cv::Mat& smoothed = maps->mass[r];
    if (smoothed.data == maps->raw[r].data) smoothed.release();  // was shared when unsmoothed
    if (layout.vote_sigma_px > 0.0) cv::GaussianBlur(maps->raw[r], smoothed, cv::Size(), layout.vote_sigma_px);
    else smoothed = maps->raw[r];
  });
}

}  // namespace lchf::detector::detail
