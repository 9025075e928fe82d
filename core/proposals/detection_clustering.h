#pragma once
// Detections of one scene's frames, brought into the world frame, grouped into instances: the
// same object at (nearly) the same pose, symmetries respected, at most one detection per frame.
#include <vector>

#include "dataset/bop_types.h"
#include "geometry/rigid3d.h"

namespace lchf::proposals {

struct WorldDetection {
  int im_id = 0;
  int obj_id = 0;
  Rigid3d world_from_model;
  double score = 0.0;  // the detector's
};

struct ClusterOptions {
  // A detection joins a cluster whose mean lies this close: the bounding-box centres within a
  // fraction of the diameter, and the rotations (closest symmetric equivalent) within an angle.
  // Wide enough for one detector's error (a few % of the diameter, some degrees) twice over,
  // narrow enough to keep two instances side by side apart (their centres are at least about
  // half a diameter apart).
  double translation_fraction = 0.2;
  double rotation_deg = 25.0;
};

struct DetectionCluster {
  int obj_id = 0;
  Rigid3d world_from_model;  // score-weighted mean of the members (their symmetric equivalents
                             // closest to the best-scored member)
  std::vector<int> members;  // indices into the detections, best score first, one per frame
  double score_sum = 0.0;
};

// Greedy in the order of score: each detection joins the nearest cluster of its object within
// the options' reach that has no detection of its frame yet, else starts one; the means are
// then recomputed and every detection assigned once more to its nearest mean (one k-means
// step, so an early weak seed does not split an instance). Clusters come out by descending
// score sum. `infos` must hold every object of `detections` (std::out_of_range otherwise).
std::vector<DetectionCluster> clusterDetections(const std::vector<WorldDetection>& detections, const ModelsInfo& infos,
                                                const ClusterOptions& options = {});

// The score-weighted mean pose of `members` of `detections`: each aligned to the symmetric
// equivalent closest to the first member, rotations averaged in the chordal (matrix) sense and
// projected back onto rotations.
Rigid3d meanPose(const std::vector<WorldDetection>& detections, const std::vector<int>& members, const ModelInfo& info);

}  // namespace lchf::proposals
