// `lchf merge`: the results of the shards of a split `lchf detect` or `lchf baseline` run
// (--shard K/N) into one results CSV, equal to the unsharded run's, checked against the
// dataset's frames (dataset/results_merge.h).
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/frame_list.h"
#include "dataset/results_merge.h"
#include "frame_job_cli.h"

namespace lchf::cli {
namespace {

struct MergeOptions {
  std::string dataset, out;
  std::vector<std::string> parts;
  FrameSelection frames;
};

int runMerge(const MergeOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  if (o.frames.shard_count != 1) {
    std::fprintf(stderr, "error: lchf merge takes the selection of the whole run, without --shard\n");
    return 2;
  }
  const std::vector<FrameRef> expected = selectFrames(*dataset, o.frames);
  std::vector<std::filesystem::path> parts(o.parts.begin(), o.parts.end());
  const std::vector<std::string> rows = mergeResults(expected, parts);
  writeMergedResults(o.out, rows);
  // The merged file's own frame list: the whole run's frames (those the shards skipped too).
  FrameList all;
  for (const auto& part : parts) {
    const FrameList list = readFrameList(frameListPathFor(part));
    all.skipped.insert(all.skipped.end(), list.skipped.begin(), list.skipped.end());
  }
  for (const FrameRef& f : expected) {
    if (std::find(all.skipped.begin(), all.skipped.end(), f) == all.skipped.end()) all.frames.push_back(f);
  }
  writeFrameList(frameListPathFor(o.out), all);
  std::printf("merged %zu parts: %zu frames, %zu detections written to %s\n", parts.size(), expected.size(), rows.size(),
              o.out.c_str());
  return 0;
}

}  // namespace

std::function<int()> addMergeCommand(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge the results CSVs of the shards of a split run (--shard K/N) into the unsharded run's, checking that "
               "every frame was run exactly once");
  cmd->add_option("--dataset", o->dataset, "the BOP dataset the shards ran on")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "merged results CSV (a frame list is written beside it)")->required();
  addFrameSelectionFlags(cmd, &o->frames);
  cmd->add_option("parts", o->parts, "the shards' results CSVs (each with its .frames.json)")->required()->check(CLI::ExistingFile);
  return [cmd, o]() { return cmd->parsed() ? runMerge(*o) : -1; };
}

}  // namespace lchf::cli
