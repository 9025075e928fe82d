#include "render/viewpoints.h"

#include "render/viewpoint_option_table.h"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace lchf {

std::string ViewpointOptions::validate() const {
  if (std::string e = validateByTable(viewpointOptionTable(), *this); !e.empty()) return e;
  // A list: not a row of the table (the CLI's --radius takes it directly).
  if (radii_mm.empty()) return "radii_mm: at least one radius";
  for (double r : radii_mm) {
    if (!(r > 0.0)) return "radii_mm: radii must be positive";
  }
  return "";
}

std::vector<Eigen::Vector3d> icosahedronVertices(int level) {
  if (level < 0 || level > 6) throw std::invalid_argument("icosahedron level must be 0 to 6");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                           {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                           {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                           {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return midpoint[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  return v;
}

Rigid3d lookAtOrigin(const Eigen::Vector3d& eye) { return lookAt(eye, Eigen::Vector3d::Zero()); }

Rigid3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& down_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d down = down_hint.normalized();
  if ((down - down.dot(z) * z).norm() < 1e-6) down = Eigen::Vector3d(0, 1, 0);  // at a pole
  const Eigen::Vector3d y = (down - down.dot(z) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  return {r, -(r * eye)};
}

std::vector<Rigid3d> sampleViewpoints(const ViewpointOptions& options) {
  if (const std::string error = options.validate(); !error.empty()) throw std::invalid_argument(error);
  std::vector<Rigid3d> views;
  for (const Eigen::Vector3d& dir : icosahedronVertices(options.level)) {
    if (options.upper_hemisphere_only && dir.z() < -1e-9) continue;
    for (double radius : options.radii_mm) {
      const Rigid3d base = lookAtOrigin(radius * dir);
      for (int k = 0; k < options.in_plane_rotations; ++k) {
        const double angle = 2.0 * M_PI * k / options.in_plane_rotations;
        const Eigen::Matrix3d roll = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        views.push_back(Rigid3d(roll, Eigen::Vector3d::Zero()) * base);
      }
    }
  }
  return views;
}

}  // namespace lchf
