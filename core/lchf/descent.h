#pragma once
// The first stage of inference (LCHF Sec. 3.2): patch centres sampled on the frame's pixels
// with depth, and each patch passed down every tree once, at each in-plane turn of the
// templates (DetectorOptions::descent.in_plane_search); the leaves reached are what every later
// round votes from.
#include <vector>

#include "geometry/camera.h"
#include "lchf/forest.h"
#include "lchf/modalities.h"
#include "lchf/vote_cache.h"

namespace lchf::detector::detail {

// Every `stride` pixels (from stride / 2) with a valid depth, in image order.
std::vector<TestPatch> samplePatches(const Modalities& image, const Intrinsics& k, int stride);

// The leaf each patch reaches in each tree at each turn (the templates turned by 360 / turns
// degrees): [(turn x patches + patch) x trees + tree].
std::vector<int> descendPatches(const Forest& forest, const Modalities& image, const Intrinsics& k,
                                const std::vector<TestPatch>& patches, int turns);

}  // namespace lchf::detector::detail
