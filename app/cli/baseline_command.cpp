// `lchf baseline`: runs the LINEMOD or PPF baseline on the frames of a dataset and writes the
// same BOP results CSV as `lchf detect`, so `lchf eval` compares all methods identically.
#include <chrono>
#include <cstdio>
#include <memory>

#include "baselines/linemod_baseline.h"
#include "baselines/ppf_baseline.h"
#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/frame_job.h"
#include "dataset/results_csv.h"
#include "frame_job_cli.h"
#include "progress_bar.h"

namespace lchf::cli {
namespace {

struct BaselineCommandOptions {
  std::string dataset, out, method = "linemod";
  std::vector<int> obj_ids;
  FrameSelection frames;
  FrameJobOptions job;
  bool no_icp = false;
  baselines::BaselineOptions baseline;
  baselines::LinemodOptions linemod;
  baselines::PpfOptions ppf;
};

int runBaseline(BaselineCommandOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  o.baseline.icp_refine = !o.no_icp;
  if (dataset->datasetCamera()) o.linemod.camera = dataset->datasetCamera()->intrinsics;
  ProgressBar progress;
  std::vector<std::unique_ptr<baselines::LinemodBaseline>> linemods;
  std::vector<std::unique_ptr<baselines::PpfBaseline>> ppfs;
  try {
    for (int id : o.obj_ids) {
      if (!dataset->modelsInfo().count(id)) {
        std::fprintf(stderr, "error: object %d is not in %s\n", id, dataset->modelsDir().c_str());
        return 2;
      }
      if (o.method == "linemod") {
        linemods.push_back(std::make_unique<baselines::LinemodBaseline>(dataset->model(id), id, o.linemod, &progress));
      } else {
        ppfs.push_back(std::make_unique<baselines::PpfBaseline>(dataset->model(id), id, o.ppf));
      }
    }
    std::vector<ResultRow> rows;
    o.job.label = o.method;
    const FrameJobSummary summary =
        runFrameJob(*dataset, selectFrames(*dataset, o.frames), o.job, &progress, [&](const Frame& frame, ProgressSink*) {
          const auto start = std::chrono::steady_clock::now();
          std::vector<baselines::BaselineDetection> found;
          for (const auto& m : linemods) {
            const auto d = m->detect(frame.colour, frame.depth_mm, frame.camera.intrinsics, o.baseline);
            found.insert(found.end(), d.begin(), d.end());
          }
          for (const auto& m : ppfs) {
            const auto d = m->detect(frame.depth_mm, frame.camera.intrinsics, o.baseline);
            found.insert(found.end(), d.begin(), d.end());
          }
          // The BOP convention: the time column is the whole image's time for all objects.
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          for (const auto& d : found) rows.push_back({frame.scene_id, frame.im_id, d.obj_id, d.score, d.cam_from_model, seconds});
        });
    writeRunResults(o.out, rows, summary, o.frames);  // atomic: complete for the frames done, however the run ended
    return reportFrameJob(summary, o.out, rows.size());
  } catch (const Cancelled&) {
    // Cancelled while the templates or models were being built: no frame was done yet.
    std::fprintf(stderr, "\ncancelled before any frame: no results written\n");
    return 130;
  }
}

}  // namespace

std::function<int()> addBaselineCommand(CLI::App& app) {
  auto o = std::make_shared<BaselineCommandOptions>();
  CLI::App* cmd = app.add_subcommand("baseline", "Run the LINEMOD or PPF baseline (OpenCV contrib) and write a BOP results CSV");
  cmd->add_option("--method", o->method, "linemod (cv::linemod) or ppf (cv::ppf_match_3d)")
      ->check(CLI::IsMember({"linemod", "ppf"}))->capture_default_str();
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--obj-id", o->obj_ids, "object id(s) to detect")->required();
  cmd->add_option("--out", o->out, "results CSV (scene_id,im_id,obj_id,score,R,t,time)")->required();
  addFrameJobFlags(cmd, &o->frames, &o->job);
  cmd->add_option("--detections", o->baseline.max_detections, "detections per frame and object")->capture_default_str();
  cmd->add_option("--min-consistency", o->baseline.min_consistency, "depth-consistency a pose needs to be kept")->capture_default_str();
  cmd->add_flag("--no-icp", o->no_icp, "skip the ICP refinement");
  cmd->add_option("--level", o->linemod.viewpoints.level, "linemod: icosahedron level of the template views")->capture_default_str();
  cmd->add_flag("--upper-hemisphere", o->linemod.viewpoints.upper_hemisphere_only, "linemod: templates from above only");
  cmd->add_option("--radius", o->linemod.radii_mm, "linemod: template distances in mm")->capture_default_str();
  cmd->add_option("--threshold", o->linemod.match_threshold, "linemod: similarity threshold (percent)")->capture_default_str();
  cmd->add_option("--sampling-step", o->ppf.relative_sampling_step, "ppf: feature grid as a fraction of the diameter")->capture_default_str();
  return [cmd, o]() { return cmd->parsed() ? runBaseline(*o) : -1; };
}

}  // namespace lchf::cli
