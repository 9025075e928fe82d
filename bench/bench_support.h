#pragma once
// What the diagnosis and benchmark programs share: the median, and the walk over a dataset's frames.
#include <algorithm>
#include <functional>
#include <vector>

#include "dataset/dataset.h"

namespace lchf::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Calls `use` with every frame of every scene, in order, until `max_frames` (0: all) of them
// were used; `use` returns false for a frame it skips (not counted). Returns the frames used.
inline int forEachFrame(const Dataset& dataset, int max_frames, const std::function<bool(const Frame&)>& use) {
  int used = 0;
  for (int scene_id : dataset.sceneIds()) {
    for (int im_id : dataset.scene(scene_id)->imageIds()) {
      if (max_frames > 0 && used >= max_frames) return used;
      used += use(dataset.loadFrame(scene_id, im_id)) ? 1 : 0;
    }
  }
  return used;
}

}  // namespace lchf::bench
