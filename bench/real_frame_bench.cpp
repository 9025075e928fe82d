// real_frame_bench: the speed of the detector users run (issue 18), on the frames of a BOP
// dataset (real-like: the LINEMOD meshes on real RGB-D backgrounds, 640x480), beside a plain
// cv::linemod match measured in the same run on the same frames.
//
//   real_frame_bench --dataset DIR --forest F [--forest F ...] [--frames N] [--presets accurate,fast]
//                    [--no-linemod] [--linemod-in-plane N] [--repeat K]
//
// Per preset: the median seconds per object and frame, per frame with every forest (the `lchf
// detect` figure, modalities included), each stage's median and share of the time, and the
// ratio to cv::linemod's median match time per object and frame. The plain match is the
// contrib detector's `match()` alone, with templates rendered from the same icosahedron views
// as the forests' training (lchf/baselines/linemod_baseline.h): no depth check, no ICP, no
// suppression. Its default templates see each view with one camera roll, as the forests' training
// does; the accurate preset also searches 8 turns about the viewing ray (in_plane_search), which
// a LINEMOD covering the same poses needs as templates: --linemod-in-plane 8 renders each view at
// 8 rolls (8 times the templates, and minutes to build). Peak memory (max RSS) at the end. The pose-search tables are built (or read from
// the disk cache) before anything is timed, as `lchf detect` has them once they are built.
#include <sys/resource.h>

#include <opencv2/rgbd/linemod.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "baselines/linemod_baseline.h"
#include "bench_support.h"
#include "dataset/dataset.h"
#include "lchf/detect_frame.h"
#include "lchf/detector_presets.h"
#include "lchf/forest_io.h"
#include "lchf/pose_search.h"

using namespace lchf;
using namespace lchf::detector;
using lchf::bench::median;

// --presets also takes this name: the accurate preset without the savings of the speed work.
const std::string kWithoutSavings = "accurate-without-savings";

namespace {

struct Args {
  std::string dataset;
  std::vector<std::string> forests;
  std::vector<std::string> presets = {"accurate", "fast"};
  int frames = 0;
  int repeat = 1;
  bool linemod = true;
  int linemod_in_plane = 1;
};

bool parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--dataset") a->dataset = value();
    else if (arg == "--forest") a->forests.push_back(value());
    else if (arg == "--frames") a->frames = std::stoi(value());
    else if (arg == "--repeat") a->repeat = std::stoi(value());
    else if (arg == "--no-linemod") a->linemod = false;
    else if (arg == "--linemod-in-plane") a->linemod_in_plane = std::stoi(value());
    else if (arg == "--presets") {
      a->presets.clear();
      std::stringstream list(value());
      for (std::string name; std::getline(list, name, ',');) a->presets.push_back(name);
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  return !a->dataset.empty() && !a->forests.empty();
}

double since(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Each stage's per object-frame times, and the whole.
struct StageSamples {
  std::vector<double> total, descent, voting, localisation, verification, labelling, refinement;
  long searches = 0, depth_renders = 0, scored_renders = 0;  // summed over the object-frames
  void add(const DetectionResult& r) {
    total.push_back(r.seconds);
    searches += r.work.pose_searches, depth_renders += r.work.depth_renders, scored_renders += r.work.scored_renders;
    descent.push_back(r.stages.descent), voting.push_back(r.stages.voting), localisation.push_back(r.stages.localisation);
    verification.push_back(r.stages.verification), labelling.push_back(r.stages.labelling), refinement.push_back(r.stages.refinement);
  }
};

void printStages(const StageSamples& s) {
  const double whole = median(s.total);
  auto row = [&](const char* name, const std::vector<double>& v) {
    const double m = median(v);
    std::printf("      %-13s %8.1f ms  %5.1f %%\n", name, 1e3 * m, whole > 0.0 ? 100.0 * m / whole : 0.0);
  };
  row("descent", s.descent), row("voting", s.voting), row("localisation", s.localisation);
  row("verification", s.verification), row("labelling", s.labelling), row("segmentation", s.refinement);
  // The work itself, which no noisy neighbour changes: the savings of the speed work show here.
  const double n = s.total.empty() ? 1.0 : static_cast<double>(s.total.size());
  std::printf("      work per object and frame (mean): %.1f pose searches, %.0f depth renders, %.0f scored renders\n",
              s.searches / n, s.depth_renders / n, s.scored_renders / n);
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  try {
    if (!parse(argc, argv, &args)) {
      std::fprintf(stderr, "usage: real_frame_bench --dataset DIR --forest F [--forest F ...] [--frames N] "
                           "[--presets accurate,fast] [--no-linemod] [--linemod-in-plane N] [--repeat K]\n");
      return 2;
    }
    const auto dataset = Dataset::open(args.dataset);
    const std::vector<std::shared_ptr<const Forest>> forests = loadForests(args.forests);
    std::map<int, std::shared_ptr<const ObjectModel>> models;
    for (const auto& f : forests) models[f->obj_id] = dataset->model(f->obj_id);
    const ModelLookup lookup = [&](int id) { return models.at(id); };
    // (The objects are prepared per preset below, outside the timings: the tables are built into
    // the disk cache the first time, then loaded.)

    std::vector<Frame> frames;
    bench::forEachFrame(*dataset, args.frames, [&](const Frame& f) {
      if (!f.hasDepth()) return false;
      frames.push_back(f);
      return true;
    });
    if (frames.empty()) throw std::invalid_argument("no frame with depth in " + args.dataset);
    std::printf("real_frame_bench: %s, %zu frames %dx%d, %zu objects, %d run(s) each\n", args.dataset.c_str(), frames.size(),
                frames[0].depth_mm.cols, frames[0].depth_mm.rows, forests.size(), args.repeat);

    // The plain cv::linemod match, per object and frame.
    double linemod_per_object = 0.0;
    if (args.linemod) {
      std::vector<double> match_times;
      size_t templates = 0;
      for (const auto& [id, model] : models) {
        baselines::LinemodOptions options;
        if (dataset->datasetCamera()) options.camera = dataset->datasetCamera()->intrinsics;
        options.viewpoints.in_plane_rotations = args.linemod_in_plane;
        const baselines::LinemodBaseline linemod(model, id, options);
        templates += static_cast<size_t>(linemod.templateCount());
        for (int rep = 0; rep < args.repeat; ++rep) {
          for (const Frame& f : frames) {
            const auto start = std::chrono::steady_clock::now();
            const auto matches = linemod.match(f.colour, f.depth_mm);
            match_times.push_back(since(start));
          }
        }
      }
      linemod_per_object = median(match_times);
      std::printf("  plain cv::linemod match (%zu templates per object on average, %d roll(s) per view): %.3f s per object and frame (median)\n",
                  templates / models.size(), args.linemod_in_plane, linemod_per_object);
    }

    for (const std::string& preset : args.presets) {
      DetectorOptions options = detectorPreset(preset == kWithoutSavings ? "accurate" : preset);
      if (preset == kWithoutSavings) {
        // The baseline of the speed work, in the same run: the accurate preset searching and
        // rendering everything the savings skip (issue 18).
        options.search.merge_peaks_within = options.search.reuse_search_within = options.turns.turn_min_depth_agreement = 0.0;
        options.verification.vote_candidates_rendered = 0;
      }
      options.keep_trace = false;  // as lchf detect runs it
      StageSamples stages;
      std::vector<double> per_frame, outside;
      // Prepared once per run, as lchf detect does (tables from the disk cache).
      const std::vector<DetectorModel> objects = prepareDetectorModels(forests, lookup, options);
      for (int rep = 0; rep < args.repeat; ++rep) {
        for (const Frame& f : frames) {
          const FrameDetection d = detectInFrame(objects, f, options);
          per_frame.push_back(d.seconds);
          double inside = 0.0;
          for (const ObjectDetection& o : d.objects) stages.add(o.result), inside += o.result.seconds;
          outside.push_back(d.seconds - inside);
        }
      }
      const double per_object = median(stages.total);
      std::printf("  %-8s %.3f s per object and frame (median of %zu)", preset.c_str(), per_object, stages.total.size());
      if (linemod_per_object > 0.0) std::printf(", %.2fx cv::linemod", per_object / linemod_per_object);
      std::printf("; %.2f s per frame with %zu objects (median of %zu)\n", median(per_frame), forests.size(), per_frame.size());
      printStages(stages);
      std::printf("      outside the stages (the modalities, once per frame): %.1f ms per frame\n",
                  1e3 * median(outside));
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("  peak memory: %.0f MB\n", usage.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "real_frame_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
