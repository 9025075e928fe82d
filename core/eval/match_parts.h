#pragma once
// A split evaluation (lchf eval --shard K/N): each shard matches its share of the images
// (matchImages) and writes the matches to a file; the merge reads every shard's file, checks
// that together they are the whole run (every shard once, the same options and results, every
// image judged once) and aggregates them into the unsharded run's report.
#include <filesystem>
#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace lchf::eval {

struct MatchPart {
  int shard_index = 1, shard_count = 1;
  int total_images = 0;      // the images the whole run judges
  std::string results_file;  // the file name (not the path) of the results evaluated
  MatchOptions options;
  bool all_gt_images = false;
  std::vector<ImageMatches> images;
};

// JSON, written atomically. Scores, errors and times round-trip exactly.
void writeMatchPart(const std::filesystem::path& path, const MatchPart& part);
// Throws DataError naming the file and the entry.
MatchPart readMatchPart(const std::filesystem::path& path);

// The whole run as one part (shard 1 of 1; the parts' options and results file; every image, in
// (scene, image) order), each file read once. Throws DataError naming the part: a shard missing or
// given twice, parts of different runs (N, options, results, image count), an image judged by two
// parts, fewer images than the run judges.
MatchPart mergeMatchParts(const std::vector<std::filesystem::path>& files);

}  // namespace lchf::eval
