#pragma once
// A tree's split templates packed for the patch probe, turned by eighths of a turn for the
// in-plane search, and the descent of one patch through them (Eq. 1: S(X, T) > tau goes
// right). What inference and the background priors' learning both run.
#include <vector>

#include "lchf/forest.h"
#include "lchf/patch_probe.h"

namespace lchf::detector {

class PackedTree {
 public:
  PackedTree(const Tree& tree, int eighths) : nodes_(tree.nodes.size()), packed_(tree.nodes.size()) {
    for (size_t n = 0; n < tree.nodes.size(); ++n) {
      const Node& node = tree.nodes[n];
      nodes_[n] = {node.left, node.right, node.leaf, node.tau};
      if (node.isLeaf()) continue;
      packed_[n] = PackedTemplate(node.templ, eighths);
      nodes_[n].count = packed_[n].count;
      nodes_[n].blocks_offset = static_cast<int>(blocks_.size());
      blocks_.insert(blocks_.end(), packed_[n].blocks.begin(), packed_[n].blocks.end());
    }
  }

  // The index of the leaf (into Tree::leaves) the patch centred at `centre` reaches.
  int leafOf(const PatchProbe& probe, cv::Point centre) const { return probe.leafOf(nodes_.data(), packed_.data(), centre); }
  // leaves[i] = leafOf(probe, centres[i]), faster (PatchProbe::leavesOf).
  void leavesOf(const PatchProbe& probe, const cv::Point* centres, size_t count, int* leaves) const {
    probe.leavesOf(nodes_.data(), packed_.data(), blocks_.data(), centres, count, leaves);
  }

 private:
  std::vector<PackedNode> nodes_;
  std::vector<PackedTemplate> packed_;
  std::vector<int32_t> blocks_;  // every template's blocks in node order, for leavesOf
};

}  // namespace lchf::detector
