#include "lchf/background_prior.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "lchf/modalities.h"
#include "lchf/patch_probe.h"

namespace lchf::detector {

void learnBackgroundPriors(Forest* forest, const std::vector<synth::BackgroundFrame>& frames,
                           const BackgroundPriorOptions& options, ProgressSink* progress) {
  if (options.stride_px < 1) throw std::invalid_argument("background prior stride_px must be >= 1");
  if (options.turns != 1 && options.turns != 2 && options.turns != 4 && options.turns != 8) {
    throw std::invalid_argument("background prior turns must be 1, 2, 4 or 8");
  }
  const size_t trees = forest->trees.size();
  std::vector<std::vector<long>> hits(trees);
  for (size_t t = 0; t < trees; ++t) hits[t].assign(forest->trees[t].leaves.size(), 0);
  std::vector<long> background_patches(trees, 0);
  for (size_t f = 0; f < frames.size(); ++f) {
    const synth::BackgroundFrame& frame = frames[f];
    const Modalities image = computeModalities(frame.colour, frame.depth_mm, frame.intrinsics, forest->modalities);
    std::vector<cv::Point> centres;
    for (int y = options.stride_px / 2; y < frame.depth_mm.rows; y += options.stride_px) {
      for (int x = options.stride_px / 2; x < frame.depth_mm.cols; x += options.stride_px) {
        if (frame.depth_mm.at<float>(y, x) > 0.0f) centres.emplace_back(x, y);
      }
    }
    const PatchProbe probe(image, frame.intrinsics, forest->patch);
    for (size_t t = 0; t < trees; ++t) {
      const Tree& tree = forest->trees[t];
      std::vector<long>& tree_hits = hits[t];
      for (int turn = 0; turn < options.turns; ++turn) {
        std::vector<PackedTemplate> packed(tree.nodes.size());
        for (size_t n = 0; n < tree.nodes.size(); ++n)
          if (!tree.nodes[n].isLeaf()) packed[n] = PackedTemplate(tree.nodes[n].templ, turn * (8 / options.turns));
        std::vector<int> leaf_of(centres.size());
        tbb::parallel_for(tbb::blocked_range<size_t>(0, centres.size(), 256), [&](const tbb::blocked_range<size_t>& range) {
          for (size_t i = range.begin(); i != range.end(); ++i) {
            int n = 0;
            while (!tree.nodes[n].isLeaf()) n = probe.exceeds(packed[n], centres[i], tree.nodes[n].tau) ? tree.nodes[n].right : tree.nodes[n].left;
            leaf_of[i] = tree.nodes[n].leaf;
          }
        });
        for (int l : leaf_of) ++tree_hits[static_cast<size_t>(l)];
        background_patches[t] += static_cast<long>(centres.size());
      }
    }
    reportProgress(progress, "learning background priors", static_cast<long>(f + 1), static_cast<long>(frames.size()));
  }
  for (size_t t = 0; t < trees; ++t) {
    std::vector<Leaf>& leaves = forest->trees[t].leaves;
    long object_patches = 0;
    for (const Leaf& l : leaves) object_patches += static_cast<long>(l.patch_indices.size());
    for (size_t l = 0; l < leaves.size(); ++l) {
      if (background_patches[t] == 0 || object_patches == 0 || hits[t][l] == 0) {
        leaves[l].background_prior = 1.0f;
        continue;
      }
      const double object_rate = static_cast<double>(leaves[l].patch_indices.size()) / static_cast<double>(object_patches);
      const double background_rate = static_cast<double>(hits[t][l]) / static_cast<double>(background_patches[t]);
      leaves[l].background_prior = static_cast<float>(object_rate / (object_rate + background_rate));
    }
  }
  forest->background_frames = static_cast<int>(frames.size());
}

}  // namespace lchf::detector
