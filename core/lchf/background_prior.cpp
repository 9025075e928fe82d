#include "lchf/background_prior.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

#include "lchf/leaf_colour.h"
#include "lchf/modalities.h"
#include "lchf/packed_tree.h"
#include "lchf/patch_probe.h"

namespace lchf::detector {
namespace {

// Per tree: the rate of colour mismatches among the training patches the tree did not train on.
std::vector<double> objectMismatchRates(const Forest& forest, const TrainingData& data) {
  std::vector<double> rates(forest.trees.size(), 0.0);
  tbb::parallel_for(size_t(0), forest.trees.size(), [&](size_t t) {
    const Tree& tree = forest.trees[t];
    std::vector<uint8_t> trained(data.patches.size(), 0);
    for (const Leaf& l : tree.leaves)
      for (uint32_t i : l.patch_indices) trained[i] = 1;
    const PackedTree packed(tree, 0);
    long held_out = 0, mismatched = 0;
    std::vector<std::vector<size_t>> by_view(data.views.size());
    for (size_t i = 0; i < data.patches.size(); ++i)
      if (!trained[i]) by_view[static_cast<size_t>(data.patches[i].view)].push_back(i);
    for (size_t v = 0; v < data.views.size(); ++v) {
      if (by_view[v].empty()) continue;
      const TrainingView& view = data.views[v];
      const PatchProbe probe(view.modalities, view.intrinsics, forest.patch);
      std::vector<cv::Point> centres;
      for (size_t i : by_view[v]) centres.push_back(data.patches[i].centre);
      std::vector<int> leaves(centres.size());
      packed.leavesOf(probe, centres.data(), centres.size(), leaves.data());
      for (size_t j = 0; j < by_view[v].size(); ++j) {
        const TrainingPatch& p = data.patches[by_view[v][j]];
        const Leaf& leaf = tree.leaves[static_cast<size_t>(leaves[j])];
        ++held_out;
        mismatched += chromaMismatch(leaf.chroma_cells, chromaCell(view.modalities.colour.at<cv::Vec3b>(p.centre)));
      }
    }
    rates[t] = held_out > 0 ? static_cast<double>(mismatched) / static_cast<double>(held_out) : 0.0;
  });
  return rates;
}

}  // namespace

void learnLeafPriors(Forest* forest, const TrainingData& data, const std::vector<RgbdFrame>& frames,
                     const BackgroundPriorOptions& options, ProgressSink* progress) {
  if (options.stride_px < 1) throw std::invalid_argument("background prior stride_px must be >= 1");
  if (options.turns_per_frame < 1 || options.turns_per_frame > 8) throw std::invalid_argument("background prior turns_per_frame must be 1 to 8");
  learnLeafColours(forest, data);
  const size_t trees = forest->trees.size();
  // hits[t][l]: background patches reaching leaf l of tree t.
  std::vector<std::vector<long>> hits(trees);
  for (size_t t = 0; t < trees; ++t) hits[t].assign(forest->trees[t].leaves.size(), 0);
  std::vector<long> background_patches(trees, 0), background_mismatches(trees, 0);
  for (size_t f = 0; f < frames.size(); ++f) {
    const RgbdFrame& frame = frames[f];
    const Modalities image = computeModalities(frame.colour, frame.depth_mm, frame.intrinsics, forest->modalities);
    std::vector<cv::Point> centres;
    std::vector<int> cells;
    for (int y = options.stride_px / 2; y < frame.depth_mm.rows; y += options.stride_px) {
      for (int x = options.stride_px / 2; x < frame.depth_mm.cols; x += options.stride_px) {
        if (!(frame.depth_mm.at<float>(y, x) > 0.0f)) continue;
        centres.emplace_back(x, y);
        cells.push_back(chromaCell(frame.colour.at<cv::Vec3b>(y, x)));
      }
    }
    const PatchProbe probe(image, frame.intrinsics, forest->patch);
    tbb::parallel_for(size_t(0), trees, [&](size_t t) {
      const Tree& tree = forest->trees[t];
      for (int k = 0; k < options.turns_per_frame; ++k) {
        const int eighths = static_cast<int>((f * options.turns_per_frame + k) % 8);
        const PackedTree packed(tree, eighths);
        std::vector<int> leaves(centres.size());
        packed.leavesOf(probe, centres.data(), centres.size(), leaves.data());
        for (size_t i = 0; i < centres.size(); ++i) {
          const int l = leaves[i];
          ++hits[t][static_cast<size_t>(l)];
          background_mismatches[t] += chromaMismatch(tree.leaves[static_cast<size_t>(l)].chroma_cells, cells[i]);
        }
        background_patches[t] += static_cast<long>(centres.size());
      }
    });
    reportProgress(progress, "learning background priors", static_cast<long>(f + 1), static_cast<long>(frames.size()));
  }
  const std::vector<double> object_mismatch = objectMismatchRates(*forest, data);
  for (size_t t = 0; t < trees; ++t) {
    std::vector<Leaf>& leaves = forest->trees[t].leaves;
    long object_patches = 0;
    for (const Leaf& l : leaves) object_patches += static_cast<long>(l.patch_indices.size());
    const double n_background = static_cast<double>(background_patches[t]);
    const double background_mismatch = n_background > 0 ? background_mismatches[t] / n_background : 0.0;
    // The colour cases' likelihood ratios, object against background, for the tree as a whole
    // (per leaf the counts are too few), floored so one case never rules the object out.
    const double ratio_match = std::max(1e-3, 1.0 - object_mismatch[t]) / std::max(1e-3, 1.0 - background_mismatch);
    const double ratio_mismatch = std::max(1e-3, object_mismatch[t]) / std::max(1e-3, background_mismatch);
    const double mismatch_factor = std::min(1.0, ratio_mismatch / ratio_match);
    for (size_t l = 0; l < leaves.size(); ++l) {
      Leaf& leaf = leaves[l];
      if (n_background == 0 || object_patches == 0) {
        leaf.background_prior = leaf.colour_mismatch_prior = 1.0f;
        continue;
      }
      // The leaf's odds: its share of the object's patches against its share of the
      // background's, one background patch added (a leaf the frames never reached is not
      // certain object).
      const double object_rate = static_cast<double>(leaf.patch_indices.size()) / static_cast<double>(object_patches);
      const double odds = object_rate / ((static_cast<double>(hits[t][l]) + 1.0) / n_background);
      leaf.background_prior = static_cast<float>(odds / (1.0 + odds));
      leaf.colour_mismatch_prior = static_cast<float>(leaf.background_prior * mismatch_factor);
    }
  }
  forest->background_frames = static_cast<int>(frames.size());
}

}  // namespace lchf::detector
