#pragma once
// The command-line side of a dataset frame job (dataset/frame_job.h), shared by `lchf detect`
// and `lchf baseline`: the frame-selection flags and the report at the end.
#include <CLI/CLI.hpp>

#include <string>

#include "dataset/frame_job.h"
#include "dataset/results_csv.h"

namespace lchf::cli {

// --scenes, --image-ids, --frames, --frame-step and --shard (of `selection`).
void addFrameSelectionFlags(CLI::App* cmd, FrameSelection* selection);
// The selection's flags and --keep-going.
void addFrameJobFlags(CLI::App* cmd, FrameSelection* selection, FrameJobOptions* options);

// The results CSV (atomic) and beside it the frame list of the run (dataset/frame_list.h),
// which `lchf merge` checks shards against.
void writeRunResults(const std::string& out, const std::vector<ResultRow>& rows, const FrameJobSummary& summary,
                     const FrameSelection& selection);

// Prints what was skipped, why the run ended early if it did, and "N frames, R detections
// written to OUT; median ... s per frame". The results of the frames done are in `out` either
// way (the caller has written them). Returns the exit code: 0 when every frame was done or
// skipped, 2 when a bad frame stopped the run, 130 when it was cancelled (Ctrl+C).
int reportFrameJob(const FrameJobSummary& summary, const std::string& out, size_t rows);

}  // namespace lchf::cli
