#pragma once
// Which frames a results file covers: written beside every results CSV of `lchf detect` and
// `lchf baseline` (RESULTS.frames.json), because the CSV alone cannot tell a frame that was
// run and had no detection from a frame that was never run. What `lchf merge` checks the
// shards of a split run against (dataset/results_merge.h).
#include <filesystem>
#include <vector>

#include "dataset/frame_job.h"

namespace lchf {

struct FrameList {
  std::vector<FrameRef> frames;   // the frames the run did, in order
  std::vector<FrameRef> skipped;  // the frames it skipped (no depth, or unreadable with --keep-going)
  int shard_index = 1;           // K of K/N (1-based)
  int shard_count = 1;           // N
  bool complete = true;          // false: the run was cancelled or stopped at a bad frame
};

// RESULTS.csv -> RESULTS.csv.frames.json
std::filesystem::path frameListPathFor(const std::filesystem::path& results_csv);

// Atomic, as the results file itself.
void writeFrameList(const std::filesystem::path& path, const FrameList& list);
// Throws DataError naming the file: missing, malformed, not a frame list, ids out of range.
FrameList readFrameList(const std::filesystem::path& path);

}  // namespace lchf
