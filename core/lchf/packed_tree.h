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
  PackedTree(const Tree& tree, int eighths) : tree_(tree), packed_(tree.nodes.size()) {
    for (size_t n = 0; n < tree.nodes.size(); ++n)
      if (!tree.nodes[n].isLeaf()) packed_[n] = PackedTemplate(tree.nodes[n].templ, eighths);
  }

  // The index of the leaf (into Tree::leaves) the patch centred at `centre` reaches.
  int leafOf(const PatchProbe& probe, cv::Point centre) const {
    int n = 0;
    while (!tree_.nodes[n].isLeaf()) n = probe.exceeds(packed_[n], centre, tree_.nodes[n].tau) ? tree_.nodes[n].right : tree_.nodes[n].left;
    return tree_.nodes[n].leaf;
  }

 private:
  const Tree& tree_;
  std::vector<PackedTemplate> packed_;
};

}  // namespace lchf::detector
