// vote_diagnosis: does the forest's vote map peak on the objects? Per ground-truth instance
// (at least 10% visible) of a forest's object, iteration 0 of the detector with the given
// options, votes only (no verification, so the votes are what is measured):
//   ratio   the vote map's largest value within 0.1 diameter (in pixels at the instance's
//           depth) of the projected true centre, over the map's largest value in the image;
//   peak    whether one of the N vote peaks (the detector's hypotheses) lies within 0.15
//           diameter of the true centre in 3D;
//   p_fg    the mean foreground probability the round voted with on the instance's visible
//           pixels, against the rest of the pixels with depth.
// Printed per object as medians and shares; the diagnosis of the real-data issue uses it to
// measure each change (before and after) on real-like sets.
//
// Usage: vote_diagnosis DATASET FOREST... [--in-plane N] [--hypotheses N] [--no-prior] [--frames N]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "bench_support.h"
#include "dataset/dataset.h"
#include "dataset/images.h"
#include "lchf/detect_frame.h"
#include "lchf/forest_io.h"

using namespace lchf;
using bench::median;

namespace {

struct Tally {
  std::vector<double> ratios;
  int instances = 0, with_peak = 0;
  double fg_in = 0.0, fg_out = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: vote_diagnosis DATASET FOREST... [--in-plane N] [--hypotheses N] [--no-prior] [--frames N]\n");
    return 2;
  }
  detector::DetectorOptions options;
  options.latent.iterations = 0;
  options.verification.verify_rotations = 0;
  options.keep_trace = true;
  int max_frames = 0;
  std::vector<std::shared_ptr<const detector::Forest>> forests;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--in-plane" && i + 1 < argc) options.descent.in_plane_search = std::atoi(argv[++i]);
    else if (a == "--hypotheses" && i + 1 < argc) options.localisation.max_hypotheses = std::atoi(argv[++i]);
    else if (a == "--frames" && i + 1 < argc) max_frames = std::atoi(argv[++i]);
    else if (a == "--no-prior") options.latent.background_prior = false;
    else forests.push_back(std::make_shared<detector::Forest>(detector::loadForest(a)));
  }
  try {
    const auto dataset = Dataset::open(argv[1]);
    std::map<int, Tally> tallies;
    int frames = 0;
    bench::forEachFrame(*dataset, max_frames, [&](const Frame& frame) {
        ++frames;
        const auto detection = detector::detectInFrame(forests, frame, options, nullptr);
        for (const auto& object : detection.objects) {
          const detector::IterationTrace& round = object.result.trace.at(0);
          double best = 0.0;
          cv::minMaxLoc(round.vote_map, nullptr, &best);
          const auto model = dataset->model(object.obj_id);
          const double diameter = dataset->modelsInfo().at(object.obj_id).diameter;
          for (size_t g = 0; g < frame.gt.size(); ++g) {
            if (frame.gt[g].obj_id != object.obj_id || frame.gt_info[g].visib_fract < 0.1) continue;
            Tally& t = tallies[object.obj_id];
            ++t.instances;
            const Eigen::Vector3d centre = frame.gt[g].cam_from_model * model->bboxCentre().cast<double>();
            const Eigen::Vector2d uv = frame.camera.intrinsics.project(centre);
            const int radius = std::max(2, static_cast<int>(0.1 * diameter * frame.camera.intrinsics.fx / centre.z()));
            cv::Mat disc(round.vote_map.size(), CV_8U, cv::Scalar(0));
            cv::circle(disc, cv::Point(static_cast<int>(uv.x()), static_cast<int>(uv.y())), radius, cv::Scalar(255), -1);
            double at_truth = 0.0;
            if (cv::countNonZero(disc) > 0) cv::minMaxLoc(round.vote_map, nullptr, &at_truth, nullptr, nullptr, disc);
            t.ratios.push_back(best > 0 ? at_truth / best : 0.0);
            bool peak = false;
            for (const auto& h : round.hypotheses) peak |= (h.centre_in_cam - centre).norm() < 0.15 * diameter;
            t.with_peak += peak;
            const cv::Mat visible = readMaskImage(dataset->scene(frame.scene_id)->layout.maskVisib(frame.im_id, static_cast<int>(g)));
            const cv::Mat has_depth = frame.depth_mm > 0;
            const cv::Mat fg = round.foreground_probability;
            t.fg_in += cv::mean(fg, visible & has_depth)[0];
            t.fg_out += cv::mean(fg, ~visible & has_depth)[0];
          }
        }
        std::fprintf(stderr, "\rframe %d", frames);
        return true;
    });
    std::printf("\nobject  instances  median ratio  peak within 0.15 d  p_fg on object  p_fg elsewhere\n");
    for (const auto& [obj_id, t] : tallies) {
      std::printf("%6d  %9d  %12.3f  %17.2f  %14.3f  %14.3f\n", obj_id, t.instances, median(t.ratios),
                  t.instances ? double(t.with_peak) / t.instances : 0.0, t.instances ? t.fg_in / t.instances : 0.0,
                  t.instances ? t.fg_out / t.instances : 0.0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
