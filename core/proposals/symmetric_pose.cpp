#include "proposals/symmetric_pose.h"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace lchf::proposals {
namespace {

// model_from_model of a turn by `angle` about a continuous symmetry's axis (through its offset).
Rigid3d turnAbout(const ContinuousSymmetry& s, double angle) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, s.axis.normalized()).toRotationMatrix();
  return {r, s.offset - r * s.offset};
}

// The turn about `s` that brings `pose * turn`'s rotation closest to `reference` (Frobenius):
// with M = R_ref^T R and the Rodrigues form of the turn, trace(M Rot(a, t)) =
// cos t (tr M - a^T M a) + sin t tr(M [a]x) + a^T M a, largest at t = atan2(tr(M [a]x), tr M - a^T M a).
double bestTurn(const Eigen::Matrix3d& reference, const Eigen::Matrix3d& rotation, const ContinuousSymmetry& s) {
  const Eigen::Vector3d a = s.axis.normalized();
  const Eigen::Matrix3d m = reference.transpose() * rotation;
  Eigen::Matrix3d cross;
  cross << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  const double along = a.dot(m * a);
  return std::atan2((m * cross).trace(), m.trace() - along);
}

}  // namespace

Rigid3d closestSymmetricPose(const Rigid3d& reference, const Rigid3d& world_from_model, const ModelInfo& info) {
  std::vector<Rigid3d> discrete{Rigid3d()};
  discrete.insert(discrete.end(), info.symmetries_discrete.begin(), info.symmetries_discrete.end());
  Rigid3d best = world_from_model;
  double best_angle = 1e9;
  for (const Rigid3d& s : discrete) {
    Rigid3d candidate = world_from_model * s;
    // A continuous symmetry is a whole circle of equivalents: the closest point on it (BOP
    // objects have at most one axis; a second would be applied after the first, as here).
    for (const ContinuousSymmetry& c : info.symmetries_continuous) {
      candidate = candidate * turnAbout(c, bestTurn(reference.rotation, candidate.rotation, c));
    }
    const double angle = rotationAngleDeg(reference.rotation, candidate.rotation);
    if (angle < best_angle) {
      best_angle = angle;
      best = candidate;
    }
  }
  return best;
}

double symmetricRotationDistanceDeg(const Rigid3d& reference, const Rigid3d& world_from_model, const ModelInfo& info) {
  return rotationAngleDeg(reference.rotation, closestSymmetricPose(reference, world_from_model, info).rotation);
}

Eigen::Vector3d centreOf(const Rigid3d& frame_from_model, const ModelInfo& info) {
  return frame_from_model * (info.min + 0.5 * info.size);
}

}  // namespace lchf::proposals
