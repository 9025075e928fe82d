#pragma once
// Poses of a symmetric object that look the same: the one closest to a reference, and how far
// apart two poses are once the symmetries are accounted for. Used to cluster detections of one
// instance seen from several frames, where the detector may report any of the equivalent poses
// (BOP's models_info symmetries: discrete model_from_model transforms and continuous axes).
#include "dataset/bop_types.h"
#include "geometry/rigid3d.h"

namespace lchf::proposals {

// Of the poses equivalent to `world_from_model` under `info`'s symmetries (itself, each discrete
// symmetry, and for continuous ones the turn about the axis that best matches), the one whose
// rotation is closest to `reference`'s. Without symmetries: `world_from_model` itself.
Rigid3d closestSymmetricPose(const Rigid3d& reference, const Rigid3d& world_from_model, const ModelInfo& info);

// Angle in degrees between `reference`'s rotation and the closest equivalent of `world_from_model`.
double symmetricRotationDistanceDeg(const Rigid3d& reference, const Rigid3d& world_from_model, const ModelInfo& info);

// The model's bounding-box centre (models_info min + size / 2) in the frame `frame_from_model` maps to.
Eigen::Vector3d centreOf(const Rigid3d& frame_from_model, const ModelInfo& info);

}  // namespace lchf::proposals
