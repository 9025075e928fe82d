#pragma once
// Building blocks for watertight procedural meshes: surfaces of revolution, prisms, boxes,
// tori, all with outward-facing triangles and per-vertex colours. Each part is closed on its
// own; an object is the union of its parts (parts may intersect, as a handle meets a cup).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "model/object_model.h"

namespace lchf::synth {

using Rgb = std::array<uint8_t, 3>;

class MeshBuilder {
 public:
  // Revolves the profile (radius, height) pairs about the z axis. The first and last points
  // must lie on the axis (radius 0) so the surface closes. `scale_x` stretches the cross
  // section into an ellipse. `colour_at(height)` colours each ring.
  void addLathe(const std::vector<Eigen::Vector2f>& profile, int segments,
                const std::function<Rgb(float)>& colour_at, float scale_x = 1.0f);
  // A closed prism: the counter-clockwise polygon in the x-z plane extruded along y over
  // [-half_depth, half_depth].
  void addPrism(const std::vector<Eigen::Vector2f>& polygon_xz, float half_depth, Rgb colour);
  void addBox(const Eigen::Vector3f& centre, const Eigen::Vector3f& size, Rgb colour);
  // A torus section about an axis through `centre`: the tube of radius `tube_radius` follows a
  // circle of radius `ring_radius` in the plane spanned by `u` and `v`, from angle a0 to a1
  // (radians); a partial torus gets flat end caps.
  void addTorus(const Eigen::Vector3f& centre, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
                float ring_radius, float tube_radius, float a0, float a1, int ring_segments,
                int tube_segments, Rgb colour);
  void addSphere(const Eigen::Vector3f& centre, float radius, int segments, Rgb colour);

  ObjectModel build(int obj_id) const;

 private:
  int addVertex(const Eigen::Vector3f& p, Rgb colour);
  void addTriangle(int a, int b, int c) { faces_.push_back({a, b, c}); }
  void addQuad(int a, int b, int c, int d) { addTriangle(a, b, c), addTriangle(a, c, d); }

  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Rgb> colours_;
  std::vector<std::array<int, 3>> faces_;
};

}  // namespace lchf::synth
