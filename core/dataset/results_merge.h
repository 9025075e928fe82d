#pragma once
// `lchf merge`: the results CSVs of the shards of one split run (--shard K/N) back into the
// results of the unsharded run, checked against the frames the run should have covered.
#include <filesystem>
#include <vector>

#include "dataset/frame_job.h"
#include "dataset/results_csv.h"

namespace lchf {

// The rows of every part as their text (every byte as the part has it), frame by frame in the
// order of `expected` (a frame's rows in its part's order): the rows and the order of the
// unsharded run; writeMergedResults writes them. Each part needs the frame list
// written beside it (dataset/frame_list.h). Throws DataError naming the part for: a part that
// is not a results CSV (its header), no frame list, a part that did not finish, parts of
// different splits or the same shard twice, a missing shard, a frame in two parts, a frame of
// `expected` no part ran, a frame `expected` does not hold, a row of a frame its part did not
// run, and a row given twice.
std::vector<std::string> mergeResults(const std::vector<FrameRef>& expected, const std::vector<std::filesystem::path>& parts);

// The header and `lines`, atomically.
void writeMergedResults(const std::filesystem::path& path, const std::vector<std::string>& lines);

}  // namespace lchf
