#pragma once
// What the baselines return per frame: poses with a score, like the LCHF detector's final
// hypotheses, so one results CSV and one evaluation serve every method.
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf::baselines {

struct BaselineDetection {
  int obj_id = 0;
  Rigid3d cam_from_model;
  double score = 0.0;            // the method's own score x the depth consistency, in [0, 1]
  double native_score = 0.0;     // LINEMOD similarity / 100, PPF votes / the best's votes
  double depth_consistency = 0.0;
};

struct BaselineOptions {
  int max_detections = 10;        // per frame and object, after non-maximum suppression
  double nms_fraction = 0.5;      // detections whose centres are closer than this x diameter merge
  double min_consistency = 0.3;   // the depth check: below this a pose is dropped
  bool icp_refine = true;         // ICP after (OpenCV's own for PPF, PCL on the mask for LINEMOD)
};

}  // namespace lchf::baselines
