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
  PackedTree(const Tree& tree, int eighths) : nodes_(tree.nodes.size()) {
    for (size_t n = 0; n < tree.nodes.size(); ++n) {
      const Node& node = tree.nodes[n];
      nodes_[n] = {node.left, node.right, node.leaf, node.tau};
      if (node.isLeaf()) continue;
      nodes_[n].blocks_offset = static_cast<int>(blocks_.size());
      nodes_[n].count = PackedTemplate::appendBlocks(node.templ, eighths, &blocks_);
    }
  }

  // The index of the leaf (into Tree::leaves) the patch centred at `centre` reaches.
  int leafOf(const PatchProbe& probe, cv::Point centre) const { return probe.leafOf(nodes_.data(), blocks_.data(), centre); }
  // leaves[i] = leafOf(probe, centres[i]), faster (PatchProbe::leavesOf).
  void leavesOf(const PatchProbe& probe, const cv::Point* centres, size_t count, int* leaves) const {
    probe.leavesOf(nodes_.data(), blocks_.data(), centres, count, leaves);
  }

 private:
  std::vector<PackedNode> nodes_;
  std::vector<int32_t> blocks_;  // every template's blocks in node order (PackedNode::blocks_offset)
};

}  // namespace lchf::detector
