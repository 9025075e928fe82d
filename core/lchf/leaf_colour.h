#pragma once
// Beyond the paper: the colours each leaf's training patches were centred on.
//
// LINEMOD's features are colour gradients and surface normals: both blind to the colour of a
// flat face, so a patch of a bin's grey wall matches a patch of an orange carton's face as
// well as the carton's own does. Every leaf also keeps the set of chromaticities, (r, g) =
// (R, G) / (R + G + B) on a 16 x 16 grid, of its patches' centre pixels, widened by one cell
// for noise; how much a test patch outside that set counts against it is learnt with the
// background priors (lchf/background_prior.h). Chromaticity does not change with the light's
// strength or the surface's angle to it, which is what shading changes; dark pixels (no
// reliable chromaticity) never count against a patch.
#include <array>
#include <cstdint>

#include <opencv2/core.hpp>

namespace lchf::detector {

struct Forest;
struct TrainingData;

constexpr int kChromaGrid = 16;
using ChromaCells = std::array<uint64_t, 4>;  // kChromaGrid^2 bits

// The chromaticity cell of a BGR pixel, or -1 when it is too dark to tell (R + G + B < 60).
int chromaCell(const cv::Vec3b& bgr);
// The cell and its 8 neighbours added to `cells`.
void addChromaCell(int cell, ChromaCells* cells);
bool hasChromaCell(const ChromaCells& cells, int cell);
inline bool chromaCellsEmpty(const ChromaCells& c) { return (c[0] | c[1] | c[2] | c[3]) == 0; }
// Whether a patch centred on chromaticity `cell` counts as a colour mismatch for a leaf with
// these cells: never for a dark pixel (-1) or a leaf without colours.
inline bool chromaMismatch(const ChromaCells& leaf_cells, int cell) {
  return cell >= 0 && !chromaCellsEmpty(leaf_cells) && !hasChromaCell(leaf_cells, cell);
}

// Sets every leaf's chroma cells from the training patches' centre pixels.
void learnLeafColours(Forest* forest, const TrainingData& data);

}  // namespace lchf::detector
