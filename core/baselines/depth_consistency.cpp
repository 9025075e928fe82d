#include "baselines/depth_consistency.h"

#include "render/rasterizer.h"

namespace lchf::baselines {

DepthConsistency depthConsistency(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                                  const Intrinsics& intrinsics, double tolerance_mm) {
  CV_Assert(depth_mm.type() == CV_32FC1);
  Intrinsics k = intrinsics;
  k.width = depth_mm.cols;
  k.height = depth_mm.rows;
  const RenderResult r = render(k, {{&model, cam_from_model}});
  DepthConsistency out;
  if (r.drawn.empty()) return out;
  for (int y = r.drawn.y; y < r.drawn.y + r.drawn.height; ++y) {
    const float* rendered = r.depth_mm.ptr<float>(y);
    const float* measured = depth_mm.ptr<float>(y);
    for (int x = r.drawn.x; x < r.drawn.x + r.drawn.width; ++x) {
      if (rendered[x] <= 0.0f || measured[x] <= 0.0f) continue;
      const double d = measured[x] - rendered[x];
      if (std::abs(d) <= tolerance_mm) {
        ++out.agreeing;
      } else if (d > 0) {
        ++out.disagreeing;
      } else {
        ++out.occluded;
      }
    }
  }
  const double counted = out.agreeing + out.disagreeing + 0.5 * out.occluded;
  out.score = counted > 0 ? out.agreeing / counted : 0.0;
  return out;
}

}  // namespace lchf::baselines
