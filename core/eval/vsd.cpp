#include "eval/vsd.h"

#include <cmath>

#include "render/rasterizer.h"

namespace lchf::eval {

double vsdFromDepths(const cv::Mat& estimate, const cv::Mat& truth, const cv::Mat& measured, const VsdOptions& options) {
  CV_Assert(estimate.type() == CV_32F && truth.type() == CV_32F && measured.type() == CV_32F);
  CV_Assert(estimate.size() == truth.size() && truth.size() == measured.size());
  const float delta = static_cast<float>(options.delta_mm), tau = static_cast<float>(options.tau_mm);
  auto visible = [&](float model, float test) { return model > 0.0f && (test == 0.0f || model - test <= delta); };
  long union_count = 0, wrong = 0;
  for (int y = 0; y < truth.rows; ++y) {
    const float* e = estimate.ptr<float>(y);
    const float* g = truth.ptr<float>(y);
    const float* m = measured.ptr<float>(y);
    for (int x = 0; x < truth.cols; ++x) {
      const bool visib_gt = visible(g[x], m[x]);
      const bool visib_est = visible(e[x], m[x]) || (visib_gt && e[x] > 0.0f);
      if (!visib_gt && !visib_est) continue;
      ++union_count;
      if (visib_gt != visib_est) ++wrong;                       // visible in one only
      else if (std::abs(e[x] - g[x]) >= tau) ++wrong;            // both, but misaligned
    }
  }
  return union_count > 0 ? static_cast<double>(wrong) / static_cast<double>(union_count) : 1.0;
}

double vsdError(const ObjectModel& model, const Rigid3d& estimate, const Rigid3d& truth, const cv::Mat& measured_depth_mm,
                const Intrinsics& intrinsics, const VsdOptions& options) {
  Intrinsics k = intrinsics;
  if (k.width <= 0 || k.height <= 0) k.width = measured_depth_mm.cols, k.height = measured_depth_mm.rows;
  RenderResult a, b;
  renderInto(k, {{&model, estimate}}, {}, &a);
  renderInto(k, {{&model, truth}}, {}, &b);
  return vsdFromDepths(a.depth_mm, b.depth_mm, measured_depth_mm, options);
}

}  // namespace lchf::eval
