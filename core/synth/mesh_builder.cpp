#include "synth/mesh_builder.h"

#include <cmath>

namespace lchf::synth {

int MeshBuilder::addVertex(const Eigen::Vector3f& p, Rgb colour) {
  vertices_.push_back(p);
  colours_.push_back(colour);
  return static_cast<int>(vertices_.size()) - 1;
}

void MeshBuilder::addLathe(const std::vector<Eigen::Vector2f>& profile, int segments,
                           const std::function<Rgb(float)>& colour_at, float scale_x) {
  const int n = static_cast<int>(profile.size());
  const int bottom = addVertex({0, 0, profile.front().y()}, colour_at(profile.front().y()));
  std::vector<int> ring_start;
  for (int i = 1; i + 1 < n; ++i) {
    ring_start.push_back(static_cast<int>(vertices_.size()));
    for (int s = 0; s < segments; ++s) {
      const float a = 2.0f * float(M_PI) * s / segments;
      addVertex({scale_x * profile[i].x() * std::cos(a), profile[i].x() * std::sin(a), profile[i].y()},
                colour_at(profile[i].y()));
    }
  }
  const int top = addVertex({0, 0, profile.back().y()}, colour_at(profile.back().y()));
  const int rings = static_cast<int>(ring_start.size());
  // Profile goes bottom to top outside: with angle counter-clockwise about +z, these
  // windings face outward.
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    addTriangle(bottom, ring_start[0] + s1, ring_start[0] + s);
    for (int r = 0; r + 1 < rings; ++r) {
      addQuad(ring_start[r] + s, ring_start[r] + s1, ring_start[r + 1] + s1, ring_start[r + 1] + s);
    }
    addTriangle(top, ring_start[rings - 1] + s, ring_start[rings - 1] + s1);
  }
}

void MeshBuilder::addPrism(const std::vector<Eigen::Vector2f>& polygon, float half_depth, Rgb colour) {
  const int n = static_cast<int>(polygon.size());
  const int front = static_cast<int>(vertices_.size());
  for (const auto& p : polygon) addVertex({p.x(), -half_depth, p.y()}, colour);
  const int back = static_cast<int>(vertices_.size());
  for (const auto& p : polygon) addVertex({p.x(), half_depth, p.y()}, colour);
  // The polygon is counter-clockwise in (x, z); seen from -y that is clockwise, so the front
  // cap (at -y, facing -y) winds as i, i+1 reversed. Caps are fans: the polygon must be convex.
  for (int i = 1; i + 1 < n; ++i) {
    addTriangle(front, front + i, front + i + 1);
    addTriangle(back, back + i + 1, back + i);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    addQuad(front + i, back + i, back + j, front + j);
  }
}

void MeshBuilder::addBox(const Eigen::Vector3f& c, const Eigen::Vector3f& size, Rgb colour) {
  const Eigen::Vector3f h = size / 2.0f;
  addPrism({{c.x() - h.x(), c.z() - h.z()}, {c.x() + h.x(), c.z() - h.z()}, {c.x() + h.x(), c.z() + h.z()},
            {c.x() - h.x(), c.z() + h.z()}},
           h.y(), colour);
  // addPrism extrudes about y = 0: shift this box's vertices to its centre's y.
  for (size_t i = vertices_.size() - 8; i < vertices_.size(); ++i) vertices_[i].y() += c.y();
}

void MeshBuilder::addTorus(const Eigen::Vector3f& centre, const Eigen::Vector3f& u_in, const Eigen::Vector3f& v_in,
                           float ring_radius, float tube_radius, float a0, float a1, int ring_segments,
                           int tube_segments, Rgb colour) {
  const Eigen::Vector3f u = u_in.normalized(), v = v_in.normalized(), w = u.cross(v);
  const bool closed = std::abs(a1 - a0) >= 2.0f * float(M_PI) - 1e-4f;
  const int rings = closed ? ring_segments : ring_segments + 1;
  const int start = static_cast<int>(vertices_.size());
  for (int r = 0; r < rings; ++r) {
    const float a = a0 + (a1 - a0) * r / ring_segments;
    const Eigen::Vector3f radial = std::cos(a) * u + std::sin(a) * v;
    const Eigen::Vector3f ring_centre = centre + ring_radius * radial;
    for (int t = 0; t < tube_segments; ++t) {
      const float b = 2.0f * float(M_PI) * t / tube_segments;
      addVertex(ring_centre + tube_radius * (std::cos(b) * radial + std::sin(b) * w), colour);
    }
  }
  const int quads = closed ? rings : rings - 1;
  for (int r = 0; r < quads; ++r) {
    const int r1 = (r + 1) % rings;
    for (int t = 0; t < tube_segments; ++t) {
      const int t1 = (t + 1) % tube_segments;
      addQuad(start + r * tube_segments + t, start + r1 * tube_segments + t,
              start + r1 * tube_segments + t1, start + r * tube_segments + t1);
    }
  }
  if (!closed) {
    for (int end = 0; end < 2; ++end) {
      const int ring = end == 0 ? 0 : rings - 1;
      const float a = end == 0 ? a0 : a1;
      const int c = addVertex(centre + ring_radius * (std::cos(a) * u + std::sin(a) * v), colour);
      for (int t = 0; t < tube_segments; ++t) {
        const int t1 = (t + 1) % tube_segments;
        // Each cap runs its ring opposite to the way the adjoining quads do.
        if (end == 0) addTriangle(c, start + ring * tube_segments + t, start + ring * tube_segments + t1);
        else addTriangle(c, start + ring * tube_segments + t1, start + ring * tube_segments + t);
      }
    }
  }
}

void MeshBuilder::addSphere(const Eigen::Vector3f& centre, float radius, int segments, Rgb colour) {
  std::vector<Eigen::Vector2f> profile;
  const int rings = segments / 2;
  for (int i = 0; i <= rings; ++i) {
    const float a = float(M_PI) * i / rings - float(M_PI) / 2.0f;
    profile.emplace_back(i == 0 || i == rings ? 0.0f : radius * std::cos(a), radius * std::sin(a));
  }
  const size_t first = vertices_.size();
  addLathe(profile, segments, [colour](float) { return colour; });
  for (size_t i = first; i < vertices_.size(); ++i) vertices_[i] += centre;
}

ObjectModel MeshBuilder::build(int obj_id) const {
  ObjectModel model;
  model.obj_id = obj_id;
  model.vertices = vertices_;
  model.colours = colours_;
  model.faces = faces_;
  model.computeNormalsIfMissing();
  return model;
}

}  // namespace lchf::synth
