#pragma once
// A recording as a handheld RGB-D camera leaves it, made from a generated scene whose truth is
// known: paired folders color/ and depth/ (PNG, depth in millimetre units as most sensors store
// it) and an OpenCV calibration file. The import tests and the end-to-end annotation flows
// start from it.
#include <filesystem>
#include <vector>

#include "dataset/dataset.h"

namespace lchf::test {

struct WrittenRecording {
  std::filesystem::path dir;          // color/, depth/, calibration.yml
  std::filesystem::path calibration;  // dir / calibration.yml
  Intrinsics intrinsics;
  std::vector<Rigid3d> true_cam_from_world;  // per frame, in image order
};

WrittenRecording writePairedRecording(const Dataset& truth, int scene_id, const std::filesystem::path& dir);

}  // namespace lchf::test
