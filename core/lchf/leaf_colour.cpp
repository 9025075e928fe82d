#include "lchf/leaf_colour.h"

#include "lchf/forest.h"
#include "lchf/training_data.h"

namespace lchf::detector {

int chromaCell(const cv::Vec3b& bgr) {
  const int sum = bgr[0] + bgr[1] + bgr[2];
  if (sum < 60) return -1;
  const int r = std::min(kChromaGrid - 1, bgr[2] * kChromaGrid / sum);
  const int g = std::min(kChromaGrid - 1, bgr[1] * kChromaGrid / sum);
  return r * kChromaGrid + g;
}

void addChromaCell(int cell, ChromaCells* cells) {
  if (cell < 0) return;
  const int r = cell / kChromaGrid, g = cell % kChromaGrid;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dg = -1; dg <= 1; ++dg) {
      const int rr = r + dr, gg = g + dg;
      if (rr < 0 || gg < 0 || rr >= kChromaGrid || gg >= kChromaGrid) continue;
      const int c = rr * kChromaGrid + gg;
      (*cells)[c / 64] |= uint64_t{1} << (c % 64);
    }
  }
}

bool hasChromaCell(const ChromaCells& cells, int cell) { return (cells[cell / 64] >> (cell % 64)) & 1u; }

void learnLeafColours(Forest* forest, const TrainingData& data) {
  for (Tree& tree : forest->trees) {
    for (Leaf& leaf : tree.leaves) {
      leaf.chroma_cells = {};
      for (uint32_t i : leaf.patch_indices) {
        const TrainingPatch& p = data.patches[i];
        addChromaCell(chromaCell(data.views[static_cast<size_t>(p.view)].modalities.colour.at<cv::Vec3b>(p.centre)), &leaf.chroma_cells);
      }
    }
  }
}

}  // namespace lchf::detector
