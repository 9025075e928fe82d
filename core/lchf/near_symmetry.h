#pragma once
// Beyond the paper: the turns under which an object's shape nearly repeats itself, found from
// its mesh, which the detector tries on each place's chosen pose (DetectorOptions::turns.axis_turns,
// quarter_turns): only colour and small parts (a handle, a gable, a label) tell them apart,
// and the votes and the pose search, which see the shape, often get them wrong.
//
// Turns about a revolution axis. A cup is a lathe body plus a handle: everything but the
// handle looks the same at any turn about the axis, so the votes and the pose search get its
// place and tilt right far more often than its turn, while a turn about the axis would have put
// the pose within ADD's limit (docs/detector.md, "Tried and measured"). Every normal line of a
// surface of revolution meets its axis. For a direction d the axis point c minimising the
// area-weighted sum of ((n x d) . (c - p))^2 over surface samples (p the point, n its face's
// normal) is linear least squares, iterated with robust weights so a handle does not pull it. The
// direction is the one that lets the largest share of the surface lie on such lines (tried
// over 642 directions and the mesh's principal axes, then refined locally).
//
// Quarter turns about the principal axes: a box-like carton's square section repeats under a
// quarter turn about its long axis, its shape under a half turn.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/rigid3d.h"
#include "model/object_model.h"

namespace lchf::detector {

struct RevolutionAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // on the axis, model frame (mm)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit
  // Share of the surface area whose normal lines meet the axis, caps (faces across the axis)
  // not counted.
  double surface_fraction = 0.0;
};

// The best axis of the mesh and its surface fraction, whatever it is (a box scores low).
// Throws std::invalid_argument for a mesh without faces of positive area.
RevolutionAxis bestRevolutionAxis(const ObjectModel& model);

// The axis when at least kRevolutionMinSurfaceFraction of the surface turns about it; else none.
// From the disk cache (keyed by the mesh's content), else fitted and saved there; nothing is kept
// in memory (the caller keeps it: lchf/detector_model.h).
inline constexpr double kRevolutionMinSurfaceFraction = 0.7;
std::optional<RevolutionAxis> revolutionAxisFor(const ObjectModel& model);

// Quarter, half and three-quarter turns about each principal axis of the surface (area-weighted
// scatter of the surface samples) through the bounding-box centre: 9 model_from_model transforms.
// Throws std::invalid_argument for a mesh without faces of positive area.
std::vector<Rigid3d> principalQuarterTurns(const ObjectModel& model);

// The model-frame transform turning the model by `angle_rad` about the axis
// (model_from_model: compose as cam_from_model * turn).
Rigid3d turnAbout(const RevolutionAxis& axis, double angle_rad);

}  // namespace lchf::detector
