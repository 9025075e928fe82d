// colour_gap: how well do the scanned meshes' vertex colours, rendered at the true pose, match
// real images? The verification's colour check counts a pixel when the chromaticity
// (b, g, r) / (b + g + r) of the render and of the image differ by less than 0.08 (L1). For
// every ground-truth instance, all instances of the frame are rendered together (so they
// occlude each other; other occluders of a real frame are not known without depth and count
// as mismatches), and on each instance's rendered pixels (every second one) the share within
// 0.08, 0.12 and 0.16 and the median distance are printed, per object as medians over its
// instances. Our own generator renders the same colours it compares, so on its frames the
// shares are near 1; on real frames they measure the gap.
// Usage: colour_gap DATASET [--frames N]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bench_support.h"
#include "dataset/dataset.h"
#include "lchf/verification.h"
#include "render/rasterizer.h"

using namespace lchf;
using bench::median;

namespace {

struct Tally {
  std::vector<double> within8, within12, within16, distance;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: colour_gap DATASET [--frames N]\n");
    return 2;
  }
  int max_frames = 0;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--frames") max_frames = std::atoi(argv[i + 1]);
  try {
    const auto dataset = Dataset::open(argv[1]);
    std::map<int, Tally> tallies;
    const int frames = bench::forEachFrame(*dataset, max_frames, [&](const Frame& frame) {
        if (frame.gt.empty()) return false;
        std::vector<std::shared_ptr<const ObjectModel>> models;
        std::vector<RenderInstance> instances;
        for (const GtInstance& g : frame.gt) {
          models.push_back(dataset->model(g.obj_id));
          instances.push_back({models.back().get(), g.cam_from_model});
        }
        RenderOptions options;
        options.want_colour = true;
        const RenderResult r = render(frame.camera.intrinsics, instances, options);
        for (size_t g = 0; g < frame.gt.size(); ++g) {
          std::vector<double> d;
          for (int y = 0; y < r.depth_mm.rows; y += 2) {
            for (int x = 0; x < r.depth_mm.cols; x += 2) {
              if (r.instance_id.at<uint16_t>(y, x) != g + 1) continue;
              d.push_back(detector::chromaticityDistance(r.colour.at<cv::Vec3b>(y, x), frame.colour.at<cv::Vec3b>(y, x)));
            }
          }
          if (d.size() < 50) continue;  // hidden by the others
          auto share = [&](double t) { return static_cast<double>(std::count_if(d.begin(), d.end(), [t](double v) { return v < t; })) / d.size(); };
          Tally& t = tallies[frame.gt[g].obj_id];
          t.within8.push_back(share(0.08)), t.within12.push_back(share(0.12)), t.within16.push_back(share(0.16));
          t.distance.push_back(median(d));
        }
        return true;
    });
    std::printf("%d frames\nobject  instances  within 0.08  within 0.12  within 0.16  median distance\n", frames);
    for (const auto& [obj_id, t] : tallies) {
      std::printf("%6d  %9zu  %11.3f  %11.3f  %11.3f  %15.3f\n", obj_id, t.distance.size(), median(t.within8),
                  median(t.within12), median(t.within16), median(t.distance));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
