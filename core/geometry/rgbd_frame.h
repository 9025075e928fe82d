#pragma once
// One RGB-D frame with its camera: what the background priors learn from (lchf/
// background_prior.h), whether generated (synth/scene_generator.h) or real (synth/
// real_background.h). A type of its own, below both, so that the detector's headers need not
// include the generator's.
#include <opencv2/core.hpp>

#include "geometry/camera.h"

namespace lchf {

struct RgbdFrame {
  Intrinsics intrinsics;
  cv::Mat colour;    // CV_8UC3 (BGR)
  cv::Mat depth_mm;  // CV_32F, 0 = no depth
};

}  // namespace lchf
