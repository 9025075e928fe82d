#include "lchf/descent.h"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "lchf/leaf_colour.h"
#include "lchf/packed_tree.h"
#include "lchf/patch_probe.h"
#include "lchf/training_data.h"

namespace lchf::detector::detail {

std::vector<TestPatch> samplePatches(const Modalities& image, const Intrinsics& k, int stride) {
  std::vector<TestPatch> patches;
  const cv::Mat& depth = image.depth_mm;
  for (int y = stride / 2; y < depth.rows; y += stride) {
    for (int x = stride / 2; x < depth.cols; x += stride) {
      const float z = depth.at<float>(y, x);
      if (!(z > 0.0f)) continue;
      TestPatch p;
      p.pixel = {x, y};
      p.point = k.backProject(x, y, z).cast<float>();
      p.ray = rayFrame(p.point);
      if (!image.colour.empty()) p.chroma_cell = chromaCell(image.colour.at<cv::Vec3b>(y, x));
      patches.push_back(p);
    }
  }
  return patches;
}

std::vector<int> descendPatches(const Forest& forest, const Modalities& image, const Intrinsics& k,
                                const std::vector<TestPatch>& patches, int turns) {
  const size_t trees = forest.trees.size();
  const size_t count = patches.size();
  std::vector<int> leaves(count * turns * trees, 0);
  const PatchProbe probe(image, k, forest.patch);
  std::vector<cv::Point> centres(count);
  for (size_t i = 0; i < count; ++i) centres[i] = patches[i].pixel;
  // Each (turn, tree) pair is one task over all patches (in image order): its packed templates
  // are built by the thread that uses them (they were built one after another, the cores
  // waiting) and stay in that core's cache while the patches go down the tree.
  tbb::parallel_for(size_t(0), static_cast<size_t>(turns) * trees, [&](size_t job) {
    const int r = static_cast<int>(job / trees);
    const size_t t = job % trees;
    const PackedTree tree(forest.trees[t], r * (8 / turns));
    int found[256];
    for (size_t begin = 0; begin < count; begin += 256) {
      const size_t n = std::min<size_t>(256, count - begin);
      tree.leavesOf(probe, &centres[begin], n, found);
      for (size_t i = 0; i < n; ++i) leaves[(r * count + begin + i) * trees + t] = found[i];
    }
  });
  return leaves;
}

}  // namespace lchf::detector::detail
