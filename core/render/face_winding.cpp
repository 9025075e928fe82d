#include "render/face_winding.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <tbb/parallel_for.h>

#include "render/rasterizer.h"
#include "render/viewpoints.h"

namespace lchf {

WindingCheck checkWinding(const ObjectModel& model, double max_changed) {
  WindingCheck check;
  if (model.vertices.empty() || model.faces.empty()) return check;
  const double diameter = model.diameter();
  if (!(diameter > 0.0) || !std::isfinite(diameter)) return check;
  // A small image (the mesh about 150 px across): the renders, their clearing and the
  // comparisons cost a quarter of a 640 x 480 one's, and holes of the clustered copies (a few
  // pixels at this size) still show.
  const Intrinsics k{287.5, 287.5, 159.5, 119.5, 320, 240};
  const double distance = diameter * k.fx / 150.0;
  const Eigen::Vector3d centre = model.bboxCentre().cast<double>();
  ObjectModel full = model, skipping = model;  // every face; the back faces of one winding skipped
  full.winding = ObjectModel::Winding::kUnknown;
  RenderOptions options;
  options.near_mm = std::max(1.0, 0.1 * distance);
  const std::vector<Eigen::Vector3d> directions = icosahedronVertices(1);
  // The share of the full renders' pixels that skipping the back faces of `winding` changes
  // (the views in parallel: the check runs for every object the detector prepares).
  auto changedShare = [&](ObjectModel::Winding winding) {
    skipping.winding = winding;
    std::atomic<long> drawn{0}, changed{0};
    tbb::parallel_for(size_t(0), directions.size(), [&](size_t d) {
      const Rigid3d cam_from_model = lookAt(centre + distance * directions[d], centre);
      RenderResult all, skipped;
      renderInto(k, {{&full, cam_from_model}}, options, &all);
      renderInto(k, {{&skipping, cam_from_model}}, options, &skipped);
      drawn += cv::countNonZero(all.depth_mm > 0.0f);
      changed += cv::countNonZero(cv::abs(all.depth_mm - skipped.depth_mm) > 1.0f);
    });
    return drawn > 0 ? static_cast<double>(changed) / static_cast<double>(drawn) : 1.0;
  };
  // Meshes are mostly wound outwards: the inward check only when the outward one fails.
  check.outward_changed = changedShare(ObjectModel::Winding::kOutward);
  if (check.outward_changed <= max_changed) {
    check.winding = ObjectModel::Winding::kOutward;
    return check;
  }
  check.inward_changed = changedShare(ObjectModel::Winding::kInward);
  if (check.inward_changed <= max_changed) check.winding = ObjectModel::Winding::kInward;
  return check;
}

}  // namespace lchf
