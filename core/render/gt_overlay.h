#pragma once
// The instance-id map of a frame's ground-truth (or detected) poses, for overlays.
#include <memory>
#include <vector>

#include "dataset/bop_types.h"
#include "geometry/camera.h"
#include "model/object_model.h"
#include "render/rasterizer.h"

namespace lchf {

struct PosedModel {
  std::shared_ptr<const ObjectModel> model;
  Rigid3d cam_from_model;
};

// CV_16U map: k + 1 where instance k is the nearest surface, 0 elsewhere.
cv::Mat renderInstanceIds(const Intrinsics& intrinsics, const std::vector<PosedModel>& instances);

}  // namespace lchf
