// Renderer benchmark (issue target: 642 views of a 10,000-triangle mesh at 640x480, depth +
// normals + mask, in at most 5 s on 2 cores). Prints the median of several runs for the
// multi-threaded renderer and, as the baseline measured in the same run, one thread.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <utility>
#include <thread>
#include <vector>

#include "model/mesh_decimation.h"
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

// The detector's verification renders: depth only, of the mesh's coarse copy (render_cell 0.04
// of the diameter, as DetectorOptions), at 700-2000 mm (the LINEMOD frames and the real-like
// benchmark). Returns the seconds and a checksum of every depth and id pixel, so a change to
// the rasteriser can be checked bit for bit against the binary before it (same checksum) as
// well as timed.
std::pair<double, uint64_t> renderDepthOnly(const lchf::ObjectModel& coarse, const std::vector<lchf::Rigid3d>& views,
                                            int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const lchf::Intrinsics k{572.4, 573.6, 325.3, 242.0, 640, 480};
  std::vector<uint64_t> sums(views.size());
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), views.size(), [&](size_t i) {
    thread_local lchf::RenderResult r;
    lchf::renderInto(k, {{&coarse, views[i]}}, lchf::RenderOptions{}, &r);
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the drawn box
    for (int y = r.drawn.y; y < r.drawn.y + r.drawn.height; ++y) {
      for (int x = r.drawn.x; x < r.drawn.x + r.drawn.width; ++x) {
        uint32_t bits;
        std::memcpy(&bits, &r.depth_mm.at<float>(y, x), 4);
        h = (h ^ (bits ^ (uint64_t(r.instance_id.at<uint16_t>(y, x)) << 32))) * 1099511628211ull;
      }
    }
    sums[i] = h;
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  uint64_t total = 0;
  for (uint64_t s : sums) total = total * 31 + s;
  return {seconds, total};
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

  const lchf::ObjectModel coarse = lchf::clusterVertices(mesh, 0.04 * 160.0);
  lchf::ViewpointOptions near_vp;
  near_vp.level = 3;
  near_vp.radii_mm = {700.0, 1300.0, 2000.0};
  std::vector<lchf::Rigid3d> near_views = lchf::sampleViewpoints(near_vp);
  std::vector<double> depth_only;
  uint64_t checksum = 0;
  for (int run = 0; run < 5; ++run) {
    const auto [seconds, sum] = renderDepthOnly(coarse, near_views, 1);
    depth_only.push_back(seconds), checksum = sum;
  }
  const double d = median(depth_only);
  std::printf("depth only, as the verification: %zu views of the %zu-triangle coarse copy, 1 thread: median %.3f s "
              "(%.1f us per view); image checksum %016llx\n",
              near_views.size(), coarse.faces.size(), d, 1e6 * d / near_views.size(), static_cast<unsigned long long>(checksum));
  return 0;
}
