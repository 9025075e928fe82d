#pragma once
// A pose graph: camera poses linked by measured relative motions (odometry between neighbouring
// frames and between frames further apart that still overlap) and by points seen from two of
// them (keypoints the user clicked), solved jointly so that one bad measurement is outvoted by
// the others instead of carried into every later frame.
//
// Gauss-Newton on SE(3) with a sparse Cholesky factorisation (Eigen), Huber-weighted edges and
// one pose held fixed. Written here rather than taken from g2o or Ceres: neither is packaged on
// the machines we support (Debian 12 has no libg2o, and Ceres would be a dependency for 150
// lines), and OpenCV's own pose graph (cv::kinfu::detail) is internal API that needs Ceres too.
#include <Eigen/Core>
#include <map>
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf::annotation {

struct PoseGraphEdge {
  int from = 0, to = 0;
  Rigid3d from_from_to;  // the measured motion: a point of `to`'s frame in `from`'s frame
  double weight = 1.0;
};

// One point seen from two cameras (a keypoint clicked in both frames, lifted from their depth):
// the poses must put both sightings on the same world point. It holds what depth alignments
// hold weakly (a camera sliding along a flat table, where the alignments all slide alike).
struct PointPairEdge {
  int from = 0, to = 0;
  Eigen::Vector3d point_in_from = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_in_to = Eigen::Vector3d::Zero();
  double sigma_mm = 2.0;  // of the distance between the two sightings in the world
};

struct PoseGraphOptions {
  int iterations = 20;
  double translation_sigma_mm = 1.0;   // an edge's expected error
  double rotation_sigma_deg = 0.1;
  double huber = 3.0;                  // in sigmas: beyond, an edge counts linearly (an outlier)
};

struct PoseGraphResult {
  std::map<int, Rigid3d> world_from_cam;
  std::map<std::pair<int, int>, double> edge_error;  // (from, to) -> whitened error after the solve
  std::vector<double> point_pair_error_mm;           // per point pair (as given), after the solve
};

// `initial` holds every pose an edge names; `fixed` stays where it is. Edges naming unknown
// poses are ignored (a point pair's error is then -1).
PoseGraphResult optimisePoseGraph(const std::map<int, Rigid3d>& initial, const std::vector<PoseGraphEdge>& edges, int fixed,
                                  const PoseGraphOptions& options = {}, const std::vector<PointPairEdge>& point_pairs = {});

}  // namespace lchf::annotation
