// `lchf detect`: runs one or more forests on the frames of a dataset and writes BOP results.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "lchf/detect_frame.h"
#include "detector_flags.h"
#include "lchf/forest_io.h"
#include "lchf/trace_io.h"
#include "progress_bar.h"
#include "util/error.h"

namespace lchf::cli {
namespace {

struct DetectOptions {
  std::string dataset, out, trace_dir;
  std::vector<std::string> forests;
  std::vector<int> scenes;      // empty: all
  std::vector<int> image_ids;   // empty: all
  int max_frames = 0;           // per scene; 0: all
  int frame_step = 1;
  bool all_hypotheses = false;  // write invalid hypotheses too
  bool keep_going = false;      // a frame that cannot be read is reported and skipped
  detector::DetectorOptions detector;
};

int runDetect(DetectOptions& o) {
  o.detector.keep_trace = !o.trace_dir.empty();
  if (std::string e = o.detector.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  const auto dataset = Dataset::open(o.dataset);
  std::vector<std::shared_ptr<const detector::Forest>> forests;
  for (const std::string& f : o.forests) forests.push_back(std::make_shared<detector::Forest>(detector::loadForest(f)));
  // The mesh for rotation verification, from the dataset's models when it has the object.
  const detector::ModelLookup models = [&](int obj_id) {
    return dataset->modelsInfo().count(obj_id) ? dataset->model(obj_id) : nullptr;
  };
  std::vector<std::pair<int, int>> frames;
  for (int scene_id : o.scenes.empty() ? dataset->sceneIds() : o.scenes) {
    const auto ids = dataset->scene(scene_id)->imageIds();
    int taken = 0;
    for (size_t i = 0; i < ids.size(); i += o.frame_step) {
      if (!o.image_ids.empty() && std::find(o.image_ids.begin(), o.image_ids.end(), ids[i]) == o.image_ids.end()) continue;
      if (o.max_frames > 0 && taken++ >= o.max_frames) break;
      frames.emplace_back(scene_id, ids[i]);
    }
  }
  std::vector<ResultRow> rows;
  ProgressBar progress;
  std::vector<double> times;
  size_t skipped = 0;
  try {
    progress.report("detecting", 0, static_cast<long>(frames.size()));  // at once, not after the first frame
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto [scene_id, im_id] = frames[f];
      Frame frame;
      try {
        frame = dataset->loadFrame(scene_id, im_id);
      } catch (const DataError& e) {
        // One bad frame does not throw away the work before it: with --keep-going it is
        // skipped; without, the run stops here and the frames done are written.
        if (!o.keep_going) {
          std::fprintf(stderr, "\nerror: %s\nstopped at scene %d image %d; writing the results of the %zu frames done "
                               "(--keep-going skips such frames)\n", e.what(), scene_id, im_id, times.size());
          writeResultsCsv(o.out, rows);
          return 2;
        }
        std::fprintf(stderr, "\nskipping scene %d image %d: %s\n", scene_id, im_id, e.what());
        ++skipped;
        continue;
      }
      if (!frame.hasDepth()) {
        std::fprintf(stderr, "\nskipping scene %d image %d: no depth\n", scene_id, im_id);
        continue;
      }
      // Ctrl+C stops within the frame, between its objects and rounds, not only between frames.
      CancellationOf cancellation(&progress);
      const detector::FrameDetection detection = detector::detectInFrame(forests, frame, o.detector, models, &cancellation);
      // The BOP convention: the time column is the whole image's time for all objects.
      times.push_back(detection.seconds);
      for (const detector::ObjectDetection& object : detection.objects) {
        for (const auto& h : object.result.hypotheses) {
          if (h.valid || o.all_hypotheses) rows.push_back({scene_id, im_id, h.obj_id, h.score, h.cam_from_model, detection.seconds});
        }
        if (!o.trace_dir.empty()) {
          char name[64];
          std::snprintf(name, sizeof name, "%06d_%06d_obj%06d", scene_id, im_id, object.obj_id);
          detector::writeTrace(std::filesystem::path(o.trace_dir) / name, object.result, frame.colour);
        }
      }
      progress.report("detecting", static_cast<long>(f + 1), static_cast<long>(frames.size()));
    }
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled after %zu frames; writing their results\n", times.size());
  }
  writeResultsCsv(o.out, rows);
  std::sort(times.begin(), times.end());
  std::printf("\n%zu frames, %zu detections written to %s; median %.3f s per frame\n", times.size(), rows.size(),
              o.out.c_str(), times.empty() ? 0.0 : times[times.size() / 2]);
  if (skipped > 0) std::printf("%zu frame(s) skipped: they could not be read (see above)\n", skipped);
  return 0;
}

}  // namespace

std::function<int()> addDetectCommand(CLI::App& app) {
  auto o = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Detect objects with trained forests and write a BOP results CSV");
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--forest", o->forests, "forest file(s), one per object")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "results CSV (scene_id,im_id,obj_id,score,R,t,time)")->required();
  addDetectorFlags(cmd, &o->detector);
  cmd->add_option("--scenes", o->scenes, "scene ids to run (default: all)");
  cmd->add_option("--image-ids", o->image_ids,
                  "only these image ids of each scene (default: all; e.g. to keep a dataset's training frames out)");
  cmd->add_option("--frames", o->max_frames, "at most this many frames per scene (0: all)")->capture_default_str();
  cmd->add_option("--frame-step", o->frame_step, "use every n-th frame")->capture_default_str();
  cmd->add_flag("--all-hypotheses", o->all_hypotheses, "also write hypotheses below --min-score");
  cmd->add_flag("--keep-going", o->keep_going,
                "report and skip a frame that cannot be read (missing, corrupt or of another size) instead of stopping "
                "there (the results of the frames done are written either way)");
  cmd->add_option("--trace", o->trace_dir, "write the per-iteration trace (images + JSON) here");
  return [cmd, o]() { return cmd->parsed() ? runDetect(*o) : -1; };
}

}  // namespace lchf::cli
