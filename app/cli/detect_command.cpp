// `lchf detect`: runs one or more forests on the frames of a dataset and writes BOP results.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/frame_job.h"
#include "dataset/results_csv.h"
#include "lchf/detect_frame.h"
#include "detector_flags.h"
#include "frame_job_cli.h"
#include "lchf/forest_io.h"
#include "lchf/trace_io.h"
#include "progress_bar.h"
#include "util/error.h"

namespace lchf::cli {
namespace {

struct DetectOptions {
  std::string dataset, out, trace_dir;
  std::vector<std::string> forests;
  FrameSelection frames;
  FrameJobOptions job{.label = "detecting"};
  bool all_hypotheses = false;  // write invalid hypotheses too
  detector::DetectorOptions detector;
};

int runDetect(DetectOptions& o) {
  o.detector.keep_trace = !o.trace_dir.empty();
  if (std::string e = o.detector.validate(); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  const auto dataset = Dataset::open(o.dataset);
  const std::vector<std::shared_ptr<const detector::Forest>> forests = detector::loadForests(o.forests);
  // The mesh for rotation verification, from the dataset's models when it has the object.
  const detector::ModelLookup models = [&](int obj_id) {
    return dataset->modelsInfo().count(obj_id) ? dataset->model(obj_id) : nullptr;
  };
  std::vector<ResultRow> rows;
  ProgressBar progress;  // from here on Ctrl+C cancels (and the results of the frames done are written)
  // Each object prepared once for the run (its pose-search table from the disk cache, or built
  // the first time), on the first frame: the progress shows 0 of N at once, and Ctrl+C during
  // the preparation stops at the first frame's first poll.
  std::vector<detector::DetectorModel> objects;
  const FrameJobSummary summary =
      runFrameJob(*dataset, selectFrames(*dataset, o.frames), o.job, &progress, [&](const Frame& frame, ProgressSink* sink) {
        // Ctrl+C stops within the frame, between its objects and rounds, not only between
        // frames; the detector's own stages stay off the frame bar.
        CancellationOf cancellation(sink);
        if (objects.empty()) objects = detector::prepareDetectorModels(forests, models, o.detector);
        const detector::FrameDetection detection = detector::detectInFrame(objects, frame, o.detector, &cancellation);
        for (const detector::ObjectDetection& object : detection.objects) {
          for (const auto& h : object.result.hypotheses) {
            // The BOP convention: the time column is the whole image's time for all objects.
            if (h.valid || o.all_hypotheses)
              rows.push_back({frame.scene_id, frame.im_id, h.obj_id, h.score, h.cam_from_model, detection.seconds});
          }
          if (!o.trace_dir.empty()) {
            char name[64];
            std::snprintf(name, sizeof name, "%06d_%06d_obj%06d", frame.scene_id, frame.im_id, object.obj_id);
            detector::writeTrace(std::filesystem::path(o.trace_dir) / name, object.result, frame.colour);
          }
        }
      });
  writeRunResults(o.out, rows, summary, o.frames);  // atomic: complete for the frames done, however the run ended
  return reportFrameJob(summary, o.out, rows.size());
}

}  // namespace

std::function<int()> addDetectCommand(CLI::App& app) {
  auto o = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand("detect", "Detect objects with trained forests and write a BOP results CSV");
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--forest", o->forests, "forest file(s), one per object")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "results CSV (scene_id,im_id,obj_id,score,R,t,time)")->required();
  addDetectorFlags(cmd, &o->detector);
  addFrameJobFlags(cmd, &o->frames, &o->job);
  cmd->add_flag("--all-hypotheses", o->all_hypotheses, "also write hypotheses below --min-score");
  cmd->add_option("--trace", o->trace_dir, "write the per-iteration trace (images + JSON) here");
  return [cmd, o]() { return cmd->parsed() ? runDetect(*o) : -1; };
}

}  // namespace lchf::cli
