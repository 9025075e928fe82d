#include "frame_job_cli.h"

#include <cstdio>

#include "dataset/frame_list.h"

namespace lchf::cli {

void addFrameSelectionFlags(CLI::App* cmd, FrameSelection* selection) {
  cmd->add_option("--scenes", selection->scenes, "scene ids to run (default: all)");
  cmd->add_option("--image-ids", selection->image_ids,
                  "only these image ids of each scene (default: all; e.g. to keep a dataset's training frames out)");
  cmd->add_option("--frames", selection->max_frames, "at most this many frames per scene (0: all)")->capture_default_str();
  cmd->add_option("--frame-step", selection->frame_step, "use every n-th frame")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option_function<std::string>(
      "--shard",
      [selection](const std::string& text) {
        if (std::string e = parseShard(text, selection); !e.empty()) throw CLI::ValidationError("--shard", e);
      },
      "K/N: run only the K-th of N shares of the selected frames (every N-th, from the K-th), for a split run that "
      "lchf merge puts back together; slurm: K and N from the Slurm job array (SLURM_ARRAY_TASK_ID, _COUNT)");
}

void addFrameJobFlags(CLI::App* cmd, FrameSelection* selection, FrameJobOptions* options) {
  addFrameSelectionFlags(cmd, selection);
  cmd->add_flag("--keep-going", options->keep_going,
                "report and skip a frame that cannot be read (missing, corrupt or of another size) instead of stopping "
                "there (the results of the frames done are written either way)");
}

void writeRunResults(const std::string& out, const std::vector<ResultRow>& rows, const FrameJobSummary& summary,
                     const FrameSelection& selection) {
  writeResultsCsv(out, rows);
  writeFrameList(frameListPathFor(out),
                 {summary.done, summary.skipped_frames, selection.shard_index, selection.shard_count, summary.complete()});
}

int reportFrameJob(const FrameJobSummary& summary, const std::string& out, size_t rows) {
  for (const std::string& why : summary.skipped) std::fprintf(stderr, "\nskipped %s\n", why.c_str());
  if (!summary.stopped.empty()) {
    std::fprintf(stderr, "\nerror: %s\nstopped there; the results of the %zu frames done are in %s (--keep-going skips "
                 "such frames)\n", summary.stopped.c_str(), summary.done.size(), out.c_str());
  } else if (summary.cancelled) {
    std::fprintf(stderr, "\ncancelled after %zu frames; their results are in %s\n", summary.done.size(), out.c_str());
  }
  std::printf("\n%zu frames, %zu detections written to %s; median %.3f s per frame\n", summary.done.size(), rows,
              out.c_str(), summary.medianSeconds());
  if (!summary.skipped.empty()) std::printf("%zu frame(s) skipped (see above)\n", summary.skipped.size());
  if (!summary.stopped.empty()) return 2;
  return summary.cancelled ? 130 : 0;
}

}  // namespace lchf::cli
