#include "model/mesh_decimation.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace lchf {

namespace {

struct Cluster {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  int count = 0;
};

uint64_t cellKey(const Eigen::Vector3f& v, const Eigen::Vector3f& origin, double cell) {
  // 21 bits per axis: 2 million cells across, far beyond any mesh this is used for.
  auto axis = [&](int a) { return static_cast<uint64_t>(std::floor((v[a] - origin[a]) / cell)) & 0x1fffffu; };
  return axis(0) | (axis(1) << 21) | (axis(2) << 42);
}

}  // namespace

ObjectModel clusterVertices(const ObjectModel& model, double cell_mm) {
  if (model.faces.empty() || !(cell_mm > 0.0)) return model;
  const Eigen::Vector3f origin = model.bboxMin();
  const bool with_normals = model.normals.size() == model.vertices.size();
  const bool with_colours = model.colours.size() == model.vertices.size();
  std::unordered_map<uint64_t, int> cluster_of_cell;
  std::vector<Cluster> clusters;
  std::vector<int> cluster_of_vertex(model.vertices.size());
  for (size_t i = 0; i < model.vertices.size(); ++i) {
    const auto [it, added] = cluster_of_cell.try_emplace(cellKey(model.vertices[i], origin, cell_mm), static_cast<int>(clusters.size()));
    if (added) clusters.emplace_back();
    Cluster& c = clusters[it->second];
    c.position += model.vertices[i].cast<double>();
    if (with_normals) c.normal += model.normals[i].cast<double>();
    if (with_colours) c.colour += Eigen::Vector3d(model.colours[i][0], model.colours[i][1], model.colours[i][2]);
    ++c.count;
    cluster_of_vertex[i] = it->second;
  }
  ObjectModel out;
  out.obj_id = model.obj_id;
  out.vertices.reserve(clusters.size());
  for (const Cluster& c : clusters) {
    out.vertices.push_back((c.position / c.count).cast<float>());
    if (with_normals) {
      const double n = c.normal.norm();
      out.normals.push_back(n > 0.0 ? Eigen::Vector3f((c.normal / n).cast<float>()) : Eigen::Vector3f::UnitZ());
    }
    if (with_colours) {
      const Eigen::Vector3d m = c.colour / c.count;
      out.colours.push_back({static_cast<uint8_t>(std::lround(m.x())), static_cast<uint8_t>(std::lround(m.y())),
                             static_cast<uint8_t>(std::lround(m.z()))});
    }
  }
  std::unordered_set<uint64_t> seen;  // faces by their sorted corners
  for (const auto& f : model.faces) {
    const int a = cluster_of_vertex[f[0]], b = cluster_of_vertex[f[1]], c = cluster_of_vertex[f[2]];
    if (a == b || b == c || a == c) continue;
    int s[3] = {a, b, c};
    std::sort(s, s + 3);
    const uint64_t key = (static_cast<uint64_t>(s[0]) << 42) ^ (static_cast<uint64_t>(s[1]) << 21) ^ static_cast<uint64_t>(s[2]);
    if (!seen.insert(key).second) continue;
    out.faces.push_back({a, b, c});
  }
  if (out.faces.empty()) return model;  // the cell swallowed the mesh: keep it as it is
  if (!with_normals) out.computeNormalsIfMissing();
  return out;
}

}  // namespace lchf
