#include "render/face_winding.h"

#include <algorithm>
#include <cmath>

#include "render/rasterizer.h"
#include "render/viewpoints.h"

namespace lchf {

WindingCheck checkWinding(const ObjectModel& model, double max_changed) {
  WindingCheck check;
  if (model.vertices.empty() || model.faces.empty()) return check;
  const double diameter = model.diameter();
  if (!(diameter > 0.0) || !std::isfinite(diameter)) return check;
  const Intrinsics k{575.0, 575.0, 319.5, 239.5, 640, 480};
  const double distance = diameter * k.fx / 200.0;
  const Eigen::Vector3d centre = model.bboxCentre().cast<double>();
  ObjectModel outward = model, inward = model, full = model;
  full.winding = ObjectModel::Winding::kUnknown;
  outward.winding = ObjectModel::Winding::kOutward;
  inward.winding = ObjectModel::Winding::kInward;
  RenderOptions options;
  options.near_mm = std::max(1.0, 0.1 * distance);
  RenderResult all, skipped;
  long drawn = 0, outward_changed = 0, inward_changed = 0;
  for (const Eigen::Vector3d& dir : icosahedronVertices(1)) {
    const Rigid3d cam_from_model = lookAt(centre + distance * dir, centre);
    renderInto(k, {{&full, cam_from_model}}, options, &all);
    drawn += cv::countNonZero(all.depth_mm > 0.0f);
    for (auto [mesh, changed] : {std::pair{&outward, &outward_changed}, std::pair{&inward, &inward_changed}}) {
      renderInto(k, {{mesh, cam_from_model}}, options, &skipped);
      const cv::Mat differs = cv::abs(all.depth_mm - skipped.depth_mm) > 1.0f;
      *changed += cv::countNonZero(differs);
    }
  }
  if (drawn == 0) return check;
  check.outward_changed = static_cast<double>(outward_changed) / static_cast<double>(drawn);
  check.inward_changed = static_cast<double>(inward_changed) / static_cast<double>(drawn);
  const bool outward_ok = check.outward_changed <= max_changed, inward_ok = check.inward_changed <= max_changed;
  if (outward_ok && (!inward_ok || check.outward_changed <= check.inward_changed)) check.winding = ObjectModel::Winding::kOutward;
  else if (inward_ok) check.winding = ObjectModel::Winding::kInward;
  return check;
}

}  // namespace lchf
