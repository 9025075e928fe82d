#pragma once
// Dense refinement of a keypoint registration on the depth images.
//
// A click is good to about a pixel, so a keypoint registration of a handheld sequence is good
// to a few millimetres at best; the depth images hold hundreds of thousands of points per frame
// that pin the poses down much better once they are close. Refining pairs one after the other
// would chain the errors again, so every frame is aligned to all the other frames at once, in
// rounds over all frames, with the reference frame held fixed as the world.
//
// Point-to-plane ICP with projective association (as in KinectFusion): a point of frame i is
// matched to the pixel of frame j it projects to, the residual is its distance to the plane of
// j's surface there. This is written here rather than with PCL's pairwise ICP because each
// frame is aligned to all the others: PCL needs a kd-tree over their fused cloud for every
// frame and round, which made the refinement of a sequence a wait of tens of seconds, while
// the depth images are their own spatial index and cost nothing to build
// (docs/annotation.md has the times). Point-to-plane also has no bias from the point spacing.
#include <map>
#include <string>
#include <vector>

#include "annotation/fused_cloud.h"

namespace lchf::annotation {

struct RegistrationIcpOptions {
  int rounds = 4;
  int iterations = 4;        // Gauss-Newton steps per frame and round
  int source_stride_px = 8;  // pixels of the frame being aligned
  int normal_step_px = 2;    // central differences over +-this many pixels for the normals
  // Small distances only: this refines a registration, it does not find one.
  double max_distance_mm = 6.0;
  double max_correction_mm = 10.0;  // a frame that would move farther keeps its pose
};

struct RegistrationIcpFrame {
  double rmse_mm = -1.0;       // point-to-plane, of the last iteration
  int correspondences = 0;
  double correction_mm = 0.0;  // how far the refinement moved the frame (centre and view point)
  std::string failure;         // why the frame kept its keypoint pose; empty when refined
};

struct RegistrationIcpResult {
  std::map<int, Rigid3d> world_from_cam;
  std::map<int, RegistrationIcpFrame> frames;
};

// `frames` carry the keypoint registration in world_from_cam; the frame `reference_im_id` does
// not move.
RegistrationIcpResult refineRegistrationWithIcp(const std::vector<RegisteredDepth>& frames, int reference_im_id,
                                                const RegistrationIcpOptions& options = {});

}  // namespace lchf::annotation
