#include "render/gt_overlay.h"

namespace lchf {

cv::Mat renderInstanceIds(const Intrinsics& intrinsics, const std::vector<PosedModel>& instances) {
  std::vector<RenderInstance> render_list;
  render_list.reserve(instances.size());
  for (const PosedModel& p : instances) render_list.push_back({p.model.get(), p.cam_from_model});
  return render(intrinsics, render_list).instance_id;
}

}  // namespace lchf
