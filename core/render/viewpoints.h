#pragma once
// Training and evaluation viewpoints on a subdivided icosahedron: cameras on spheres around the
// object, looking at its centre.
//
// The up vector: each camera's image y axis points along the projection of the model's -z
// ("down" for a standing object) onto the image plane. Near the poles that projection
// vanishes, so there the model's +y is used instead; the switch happens only within 1e-6 of
// the poles, so every frame is well defined and continuous away from them.
#include <string>
#include <vector>

#include "geometry/rigid3d.h"

namespace lchf {

struct ViewpointOptions {
  int level = 2;                      // 0..4: 12, 42, 162, 642, 2562 directions
  bool upper_hemisphere_only = false; // keep directions with z >= 0 (camera above the table)
  std::vector<double> radii_mm = {700.0};
  int in_plane_rotations = 1;         // rotations about the optical axis, evenly over 360 degrees
  // Empty when valid; else names the field and the rule.
  std::string validate() const;
};

// Unit vertices of the icosahedron subdivided `level` times (each triangle into four, vertices
// pushed to the sphere). Deterministic order.
std::vector<Eigen::Vector3d> icosahedronVertices(int level);

// cam_from_world for a camera at `eye` looking at `target` (world frame, mm) whose image y
// axis points as close to `down` as possible; when `down` is along the viewing direction the
// world's +y serves instead.
Rigid3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
               const Eigen::Vector3d& down = Eigen::Vector3d(0, 0, -1));
// cam_from_model for a camera at `eye` (model frame, mm) looking at the model origin.
Rigid3d lookAtOrigin(const Eigen::Vector3d& eye);

std::vector<Rigid3d> sampleViewpoints(const ViewpointOptions& options);

}  // namespace lchf
