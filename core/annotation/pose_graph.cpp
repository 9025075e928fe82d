#include "annotation/pose_graph.h"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

namespace lchf::annotation {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d expRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  return angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d logRotation(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// The pose moved by a small step in its own frame: rotation then translation along its axes.
Rigid3d moved(const Rigid3d& pose, const Vector6& step) {
  return Rigid3d(pose.rotation * expRotation(step.head<3>()), pose.translation + pose.rotation * step.tail<3>());
}

struct Whitening {
  double rotation, translation;  // 1 / sigma
};

// The edge's error: how far the poses' relative motion is from the measured one, in sigmas.
Vector6 edgeError(const Rigid3d& from, const Rigid3d& to, const PoseGraphEdge& e, const Whitening& w) {
  const Rigid3d error = e.from_from_to.inverse() * (from.inverse() * to);
  Vector6 out;
  out.head<3>() = logRotation(error.rotation) * w.rotation;
  out.tail<3>() = error.translation * w.translation;
  return out;
}

// Adds one edge's Gauss-Newton terms (numeric Jacobians: 12 small steps; the analytic ones of
// SE(3) gain nothing at this size), Huber-weighted in sigmas. `error_of(from, to)` is whitened.
template <int D, typename ErrorOf>
void addTerms(const Rigid3d& from, const Rigid3d& to, int block_from, int block_to, double edge_weight, double huber,
              const ErrorOf& error_of, std::vector<Eigen::Triplet<double>>* triplets, Eigen::VectorXd* gradient) {
  using Vector = Eigen::Matrix<double, D, 1>;
  const Vector error = error_of(from, to);
  const double norm = error.norm();
  const double weight = edge_weight * (norm <= huber ? 1.0 : huber / norm);
  Eigen::Matrix<double, D, 12> jacobian;
  for (int k = 0; k < 12; ++k) {
    Vector6 step = Vector6::Zero();
    const double h = k % 6 < 3 ? 1e-7 : 1e-5;
    step(k % 6) = h;
    const Vector moved_error = k < 6 ? error_of(moved(from, step), to) : error_of(from, moved(to, step));
    jacobian.col(k) = (moved_error - error) / h;
  }
  const int blocks[2] = {block_from, block_to};
  for (int a = 0; a < 2; ++a) {
    if (blocks[a] < 0) continue;
    const auto ja = jacobian.template middleCols<6>(6 * a);
    gradient->segment<6>(6 * blocks[a]) += weight * ja.transpose() * error;
    for (int b = 0; b < 2; ++b) {
      if (blocks[b] < 0) continue;
      const Eigen::Matrix<double, 6, 6> block = weight * ja.transpose() * jacobian.template middleCols<6>(6 * b);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) triplets->emplace_back(6 * blocks[a] + r, 6 * blocks[b] + c, block(r, c));
    }
  }
}

// How far apart the two sightings land in the world, in sigmas.
Eigen::Vector3d pointPairError(const Rigid3d& from, const Rigid3d& to, const PointPairEdge& e) {
  return (from * e.point_in_from - to * e.point_in_to) / e.sigma_mm;
}

}  // namespace

PoseGraphResult optimisePoseGraph(const std::map<int, Rigid3d>& initial, const std::vector<PoseGraphEdge>& edges, int fixed,
                                  const PoseGraphOptions& options, const std::vector<PointPairEdge>& point_pairs) {
  PoseGraphResult result;
  result.world_from_cam = initial;
  std::map<int, int> index;  // free poses -> block
  for (const auto& [id, pose] : initial) {
    if (id != fixed) index.emplace(id, static_cast<int>(index.size()));
  }
  auto blockOf = [&](int id) { return index.count(id) ? index.at(id) : -1; };
  std::vector<const PoseGraphEdge*> used;
  for (const PoseGraphEdge& e : edges) {
    if (initial.count(e.from) && initial.count(e.to) && e.from != e.to && e.weight > 0.0) used.push_back(&e);
  }
  std::vector<const PointPairEdge*> used_pairs;
  for (const PointPairEdge& e : point_pairs) {
    if (initial.count(e.from) && initial.count(e.to) && e.from != e.to && e.sigma_mm > 0.0) used_pairs.push_back(&e);
  }
  const Whitening w{1.0 / (options.rotation_sigma_deg * M_PI / 180.0), 1.0 / options.translation_sigma_mm};
  const int n = static_cast<int>(index.size()) * 6;
  for (int iteration = 0; iteration < options.iterations && n > 0; ++iteration) {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd gradient = Eigen::VectorXd::Zero(n);
    for (const PoseGraphEdge* e : used) {
      addTerms<6>(result.world_from_cam.at(e->from), result.world_from_cam.at(e->to), blockOf(e->from), blockOf(e->to),
                  e->weight, options.huber, [&](const Rigid3d& a, const Rigid3d& b) { return edgeError(a, b, *e, w); },
                  &triplets, &gradient);
    }
    for (const PointPairEdge* e : used_pairs) {
      addTerms<3>(result.world_from_cam.at(e->from), result.world_from_cam.at(e->to), blockOf(e->from), blockOf(e->to), 1.0,
                  options.huber, [&](const Rigid3d& a, const Rigid3d& b) { return pointPairError(a, b, *e); }, &triplets,
                  &gradient);
    }
    // A little damping keeps poses no edge reaches (or only one weak edge) from a singular system.
    for (int i = 0; i < n; ++i) triplets.emplace_back(i, i, 1e-6);
    Eigen::SparseMatrix<double> h(n, n);
    h.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd step = solver.solve(-gradient);
    if (solver.info() != Eigen::Success || !step.allFinite()) break;
    for (const auto& [id, block] : index) result.world_from_cam[id] = moved(result.world_from_cam[id], step.segment<6>(6 * block));
    if (step.lpNorm<Eigen::Infinity>() < 1e-9) break;
  }
  for (const PoseGraphEdge* e : used) {
    result.edge_error[{e->from, e->to}] =
        edgeError(result.world_from_cam.at(e->from), result.world_from_cam.at(e->to), *e, w).norm();
  }
  for (const PointPairEdge& e : point_pairs) {
    const bool known = result.world_from_cam.count(e.from) && result.world_from_cam.count(e.to);
    result.point_pair_error_mm.push_back(
        known ? (result.world_from_cam.at(e.from) * e.point_in_from - result.world_from_cam.at(e.to) * e.point_in_to).norm() : -1.0);
  }
  return result;
}

}  // namespace lchf::annotation
