// Renderer benchmark (issue target: 642 views of a 10,000-triangle mesh at 640x480, depth +
// normals + mask, in at most 5 s on 2 cores). Prints the median of several runs for the
// multi-threaded renderer and, as the baseline measured in the same run, one thread.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "render/rasterizer.h"
#include "render/viewpoints.h"
#include "synth/mesh_builder.h"

namespace {

lchf::ObjectModel tenThousandTriangleMesh() {
  // A lumpy surface of revolution: 100 segments x 51 profile points = 9,800 triangles.
  std::vector<Eigen::Vector2f> profile;
  const int rings = 50;
  for (int i = 0; i <= rings; ++i) {
    const float a = float(M_PI) * i / rings - float(M_PI) / 2.0f;
    const float r = (i == 0 || i == rings) ? 0.0f : 60.0f * std::cos(a) * (1.0f + 0.15f * std::sin(6.0f * a));
    profile.emplace_back(r, 80.0f * std::sin(a));
  }
  lchf::synth::MeshBuilder b;
  b.addLathe(profile, 100, [](float z) { return lchf::synth::Rgb{200, uint8_t(100 + z), 50}; }, 1.3f);
  return b.build(1);
}

double renderAll(const lchf::ObjectModel& mesh, const std::vector<lchf::Rigid3d>& views, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const lchf::Intrinsics k{575.0, 575.0, 319.5, 239.5, 640, 480};
  lchf::RenderOptions options;
  options.want_normals = true;
  std::vector<long> covered(views.size());
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
    thread_local lchf::RenderResult r;  // buffers reused across views, as training does
    lchf::renderInto(k, {{&mesh, views[i]}}, options, &r);
    covered[i] = r.drawn.area() > 0 ? cv::countNonZero(r.instance_id(r.drawn)) : 0;  // the mask output
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long total = 0;
  for (long c : covered) total += c;
  if (total == 0) std::printf("warning: nothing was drawn\n");
  return seconds;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const lchf::ObjectModel mesh = tenThousandTriangleMesh();
  lchf::ViewpointOptions vp;
  vp.level = 3;
  vp.radii_mm = {600.0};
  const std::vector<lchf::Rigid3d> views = lchf::sampleViewpoints(vp);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::printf("render_bench: %zu views of a %zu-triangle mesh, 640x480, depth + normals + mask\n", views.size(),
              mesh.faces.size());
  std::vector<double> parallel, single;
  for (int run = 0; run < 5; ++run) {
    parallel.push_back(renderAll(mesh, views, cores));
    single.push_back(renderAll(mesh, views, 1));
  }
  const double p = median(parallel), s = median(single);
  std::printf("  %d threads: median %.3f s  (%.0f views/s)\n", cores, p, views.size() / p);
  std::printf("  1 thread (baseline): median %.3f s  (%.0f views/s)\n", s, views.size() / s);
  std::printf("  speed-up %.2fx; target: 642 views in <= 5 s: %s\n", s / p, p <= 5.0 ? "met" : "MISSED");
  return 0;
}
