#pragma once
// Pose errors of the paper (Sec. 4, Eq. 10-11): ADD, the mean distance between the model's
// points under the estimated and the true pose, for objects without symmetries; ADI, the mean
// distance from each estimated point to the closest true point, for symmetric ones.
#include <memory>
#include <vector>

#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::eval {

double addError(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth);

// ADI with a kd-tree over the true-pose points (PCL). Built once per (model, truth) pair.
double adiError(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth);
// The same by brute force, O(n^2): the reference the kd-tree version is tested against.
double adiErrorBruteForce(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth);

// Points for the error: the model's vertices, subsampled to at most `max_points` evenly.
std::vector<Eigen::Vector3f> evaluationPoints(const ObjectModel& model, size_t max_points = 2000);

// ADI for symmetric objects, ADD otherwise.
double poseError(const std::vector<Eigen::Vector3f>& points, bool symmetric, const Rigid3d& estimate,
                 const Rigid3d& truth);

}  // namespace lchf::eval
