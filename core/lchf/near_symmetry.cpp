#include "lchf/near_symmetry.h"

#include "lchf/pose_search_cache.h"
#include "lchf/revolution_axis_cache.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "render/viewpoints.h"

namespace lchf::detector {
namespace {

struct Face {  // a sample of the surface: a point, its face's normal, the area it stands for
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  // unit
  double area = 0.0;
};

// Points spread over the surface about `spacing` apart (at least one per face), so a large flat
// triangle is judged over its whole extent, not at its centroid alone (a 40-face carton's
// centroids happened to lie on the normal lines of a skew axis). Deterministic.
std::vector<Face> surfaceSamples(const ObjectModel& model, double spacing) {
  std::vector<Face> samples;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& f : model.faces) {
    const Eigen::Vector3d a = model.vertices[f[0]].cast<double>(), b = model.vertices[f[1]].cast<double>(),
                          c = model.vertices[f[2]].cast<double>();
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double twice_area = cross.norm();
    if (!(twice_area > 1e-9) || !std::isfinite(twice_area)) continue;
    const double area = 0.5 * twice_area;
    const int count = std::clamp(static_cast<int>(std::lround(area / (spacing * spacing))), 1, 4096);
    const Eigen::Vector3d normal = cross / twice_area;
    if (count == 1) {
      samples.push_back({(a + b + c) / 3.0, normal, area});
      continue;
    }
    for (int i = 0; i < count; ++i) {
      double s = unit(rng), t = unit(rng);
      if (s + t > 1.0) s = 1.0 - s, t = 1.0 - t;
      samples.push_back({a + s * (b - a) + t * (c - a), normal, area / count});
    }
  }
  return samples;
}

// The surface's total area and principal axes (eigenvectors of the area-weighted scatter of
// the samples, by increasing spread).
struct PrincipalAxes {
  double total_area = 0.0;
  Eigen::Matrix3d axes;  // columns
};
PrincipalAxes principalAxesOf(const std::vector<Face>& faces) {
  PrincipalAxes p;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Face& f : faces) p.total_area += f.area, mean += f.area * f.centroid;
  mean /= p.total_area;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Face& f : faces) scatter += f.area * (f.centroid - mean) * (f.centroid - mean).transpose();
  p.axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors();
  return p;
}

struct AxisFit {
  Eigen::Vector3d point;
  double smooth_score = 0.0;   // sum of area x max(0, 1 - (r / tol)^2) over the side (non-cap) area
  double surface_fraction = 0.0;
};

// The axis point for direction `d` by iteratively reweighted least squares (Cauchy weights),
// and how much of the surface it explains. The point is kept in the plane through `origin`
// perpendicular to d (along d any point serves).
AxisFit fitAxisPoint(const std::vector<Face>& faces, const Eigen::Vector3d& d, const Eigen::Vector3d& origin,
                     double tolerance, double total_area) {
  const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
  // The residual of face f at c = origin + alpha u + beta v: (n_f x d) . (c - p_f), i.e. the
  // distance between the normal line and the axis times the sine of their angle (0 for
  // faces whose normal is along the axis: discs on it, or any cap).
  std::vector<Eigen::Vector3d> rows(faces.size());  // (a_f, b_f, e_f): r = a + alpha b + beta e
  for (size_t i = 0; i < faces.size(); ++i) {
    const Eigen::Vector3d m = faces[i].normal.cross(d);
    rows[i] = {m.dot(origin - faces[i].centroid), m.dot(u), m.dot(v)};
  }
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  const double inv_tol2 = 1.0 / (tolerance * tolerance);
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Matrix2d normal_matrix = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < faces.size(); ++i) {
      const double r = rows[i].x() + x.x() * rows[i].y() + x.y() * rows[i].z();
      const double w = faces[i].area / (1.0 + (iteration == 0 ? 0.0 : r * r * inv_tol2));
      const Eigen::Vector2d g(rows[i].y(), rows[i].z());
      normal_matrix += w * g * g.transpose();
      rhs -= w * rows[i].x() * g;
    }
    // Nearly singular when almost every face is a cap: the point is then undetermined and
    // the origin's projection is as good as any.
    if (std::abs(normal_matrix.determinant()) < 1e-12 * (1.0 + normal_matrix.squaredNorm())) break;
    x = normal_matrix.ldlt().solve(rhs);
  }
  AxisFit fit;
  fit.point = origin + x.x() * u + x.y() * v;
  // Caps (normals within 10 degrees of the axis) count neither way: every flat face across the
  // axis meets it trivially, and a box's end faces would make it a lathe.
  const double cap_sine2 = std::pow(std::sin(10.0 * M_PI / 180.0), 2);
  double smooth = 0.0, inlier_area = 0.0, side_area = 0.0;
  for (size_t i = 0; i < faces.size(); ++i) {
    if (faces[i].normal.cross(d).squaredNorm() < cap_sine2) continue;
    side_area += faces[i].area;
    const double r = rows[i].x() + x.x() * rows[i].y() + x.y() * rows[i].z();
    const double q = r * r * inv_tol2;
    if (q < 1.0) smooth += faces[i].area * (1.0 - q), inlier_area += faces[i].area;
  }
  // A direction along which nearly everything is a cap (a thin plate's normal) says nothing.
  if (side_area < 0.1 * total_area) return fit;
  fit.smooth_score = smooth / side_area;
  fit.surface_fraction = inlier_area / side_area;
  return fit;
}

}  // namespace

RevolutionAxis bestRevolutionAxis(const ObjectModel& model) {
  // 2% of the bounding box's diagonal: a 48-segment lathe's facets put their normal lines up
  // to ~1 mm off the axis of a 120 mm cup.
  const double tolerance = 0.02 * model.bboxSize().cast<double>().norm();
  const std::vector<Face> faces = surfaceSamples(model, tolerance);
  if (faces.empty()) throw std::invalid_argument("revolution axis: the mesh has no face of positive area");
  const PrincipalAxes principal = principalAxesOf(faces);
  const double total_area = principal.total_area;
  const Eigen::Vector3d origin = model.bboxCentre().cast<double>();
  // Candidate directions: the sphere (~8 degrees apart), the model axes and the principal
  // axes of the surface (lathes are usually modelled along one of them).
  std::vector<Eigen::Vector3d> directions = icosahedronVertices(3);
  for (int a = 0; a < 3; ++a) directions.push_back(Eigen::Vector3d::Unit(a)), directions.push_back(principal.axes.col(a));
  Eigen::Vector3d best_d = directions.front();
  AxisFit best = fitAxisPoint(faces, best_d, origin, tolerance, total_area);
  for (const Eigen::Vector3d& d : directions) {
    const AxisFit fit = fitAxisPoint(faces, d, origin, tolerance, total_area);
    if (fit.smooth_score > best.smooth_score) best = fit, best_d = d;
  }
  // Local refinement: tilts about two perpendicular axes, halving from 4 degrees.
  for (double step_deg = 4.0; step_deg >= 0.25; step_deg *= 0.5) {
    bool improved = true;
    while (improved) {
      improved = false;
      const Eigen::Vector3d u = best_d.unitOrthogonal(), v = best_d.cross(u);
      const Eigen::Vector3d tilts[] = {u, -u, v, -v};
      for (const Eigen::Vector3d& about : tilts) {
        const Eigen::Vector3d d = Eigen::AngleAxisd(step_deg * M_PI / 180.0, about) * best_d;
        const AxisFit fit = fitAxisPoint(faces, d, origin, tolerance, total_area);
        if (fit.smooth_score > best.smooth_score + 1e-9) best = fit, best_d = d, improved = true;
      }
    }
  }
  RevolutionAxis axis;
  axis.direction = best_d.normalized();
  // The point nearest the bounding-box centre (any point on the line serves).
  axis.point = best.point + axis.direction * axis.direction.dot(origin - best.point);
  axis.surface_fraction = best.surface_fraction;
  return axis;
}

std::optional<RevolutionAxis> revolutionAxisFor(const ObjectModel& model) {
  const uint64_t key = meshFingerprint(model);
  // The disk cache (lchf/revolution_axis_cache.h), else the fit, which is saved there.
  const std::filesystem::path dir = poseSearchCacheDir();
  const std::optional<RevolutionAxis> axis = loadOrBuildOnDisk<std::optional<RevolutionAxis>>(
      dir.empty() ? std::filesystem::path() : revolutionAxisCacheFile(dir, key),
      [&](const std::filesystem::path& file) -> std::optional<std::optional<RevolutionAxis>> {
        const std::optional<CachedRevolutionAxis> cached = loadRevolutionAxis(file, key);
        if (!cached) return std::nullopt;
        return std::optional<std::optional<RevolutionAxis>>(std::in_place, cached->axis);  // "no axis" is an answer too
      },
      [&]() -> std::optional<RevolutionAxis> {
        if (model.faces.empty()) return std::nullopt;
        const RevolutionAxis best = bestRevolutionAxis(model);
        if (best.surface_fraction < kRevolutionMinSurfaceFraction) return std::nullopt;
        return best;
      },
      [&](const std::filesystem::path& file, const std::optional<RevolutionAxis>& fitted) { saveRevolutionAxis(file, fitted, key); });
  return axis;
}

std::vector<Rigid3d> principalQuarterTurns(const ObjectModel& model) {
  const std::vector<Face> faces = surfaceSamples(model, 0.02 * model.bboxSize().cast<double>().norm());
  if (faces.empty()) throw std::invalid_argument("principal turns: the mesh has no face of positive area");
  const PrincipalAxes principal = principalAxesOf(faces);
  RevolutionAxis axis;
  axis.point = model.bboxCentre().cast<double>();
  std::vector<Rigid3d> turns;
  for (int a = 0; a < 3; ++a) {
    axis.direction = principal.axes.col(a).normalized();
    for (int quarter = 1; quarter <= 3; ++quarter) turns.push_back(turnAbout(axis, 0.5 * M_PI * quarter));
  }
  return turns;
}

Rigid3d turnAbout(const RevolutionAxis& axis, double angle_rad) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle_rad, axis.direction).toRotationMatrix();
  return Rigid3d(r, axis.point - r * axis.point);
}

}  // namespace lchf::detector
