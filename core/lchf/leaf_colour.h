#pragma once
// Beyond the paper: the colours each leaf's training patches were centred on.
//
// LINEMOD's features are colour gradients and surface normals: both blind to the colour of a
// flat face. A patch of a bin's grey wall matches a patch of an orange carton's face as well
// as the carton itself does (the carton's forest lit up a bin's walls more than the cartons;
// priors learnt from background frames did not separate them, because the same leaves hold the
// carton's faces). So every leaf also keeps the set of chromaticities, (r, g) = (R, G) /
// (R + G + B) on a 16 x 16 grid, of its patches' centre pixels, widened by one cell for noise
// and lighting; a test patch whose centre's chromaticity is not in its leaf's set votes with a
// small weight. Chromaticity does not change with the light's strength or the surface's
// angle to it, which is what a rendered or lit object's shading changes; dark pixels (no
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

// Sets every leaf's chroma cells from the training patches' centre pixels.
void learnLeafColours(Forest* forest, const TrainingData& data);

}  // namespace lchf::detector
