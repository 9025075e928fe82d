// The one dataset frame job (dataset/frame_job.h) every per-frame run uses: frame selection,
// progress, cancel inside a frame, and a frame that cannot be read stopping the run or being
// skipped, on a small generated dataset.
#include "dataset/frame_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "dataset/bop_layout.h"
#include "synth/scene_generator.h"
#include "test_support.h"
#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

// Two scenes of five frames, small images.
std::shared_ptr<Dataset> fiveByTwo(const test::TempDir& dir) {
  synth::SceneGeneratorOptions options;
  options.object_ids = {1};
  options.instances_per_object = 1;
  options.distractors = 0;
  options.foreground_occluders = 0;
  options.scenes = 2;
  options.frames_per_scene = 5;
  options.intrinsics = {300.0, 300.0, 79.5, 59.5, 160, 120};
  synth::generateDataset(dir / "set", options);
  return Dataset::open(dir / "set");
}

// Records every report; cancels when told to at a given report count.
class Recorder : public ProgressSink {
 public:
  void report(const std::string& stage, long done, long total) override {
    reports.push_back(stage + " " + std::to_string(done) + "/" + std::to_string(total));
  }
  bool cancelled() const override { return cancel; }
  std::vector<std::string> reports;
  bool cancel = false;
};

TEST(FrameJob, SelectsByScenesImagesStepAndCount) {
  test::TempDir dir;
  const auto dataset = fiveByTwo(dir);
  const std::vector<int> scenes = dataset->sceneIds();
  ASSERT_EQ(scenes.size(), 2u);
  EXPECT_EQ(selectFrames(*dataset, {}).size(), 10u);
  const auto first = selectFrames(*dataset, {.scenes = {scenes[1]}});
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first.front().scene_id, scenes[1]);
  const std::vector<int> ids = dataset->scene(scenes[0])->imageIds();
  // Every second image, at most two per scene: images 0 and 2 of each scene.
  const auto stepped = selectFrames(*dataset, {.max_frames = 2, .frame_step = 2});
  ASSERT_EQ(stepped.size(), 4u);
  EXPECT_EQ(stepped[0], (FrameRef{scenes[0], ids[0]}));
  EXPECT_EQ(stepped[1], (FrameRef{scenes[0], ids[2]}));
  EXPECT_EQ(stepped[2].scene_id, scenes[1]);
  const auto picked = selectFrames(*dataset, {.scenes = {scenes[0]}, .image_ids = {ids[3], ids[1]}});
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_EQ(picked[0].im_id, ids[1]);  // in the scene's order
  EXPECT_THROW(selectFrames(*dataset, {.frame_step = 0}), std::invalid_argument);
  EXPECT_THROW(selectFrames(*dataset, {.max_frames = -1}), std::invalid_argument);
  EXPECT_THROW(selectFrames(*dataset, {.scenes = {4711}}), DataError);
}

// N shards do exactly the unsharded frames, every frame once, as evenly as can be.
TEST(FrameJob, ShardsSplitTheSelectionExactly) {
  test::TempDir dir;
  const auto dataset = fiveByTwo(dir);
  const auto all = selectFrames(*dataset, {.frame_step = 1});
  for (int n : {1, 2, 3, 4, 11}) {
    std::vector<FrameRef> together;
    for (int k = 1; k <= n; ++k) {
      FrameSelection s;
      ASSERT_EQ(parseShard(std::to_string(k) + "/" + std::to_string(n), &s), "");
      const auto part = selectFrames(*dataset, s);
      EXPECT_LE(part.size(), (all.size() + n - 1) / n) << k << "/" << n;
      EXPECT_GE(part.size(), all.size() / n) << k << "/" << n;
      together.insert(together.end(), part.begin(), part.end());
    }
    std::sort(together.begin(), together.end(), [](const FrameRef& a, const FrameRef& b) {
      return std::make_pair(a.scene_id, a.im_id) < std::make_pair(b.scene_id, b.im_id);
    });
    EXPECT_EQ(together, all) << n << " shards";
  }
  FrameSelection s;
  EXPECT_NE(parseShard("0/3", &s), "");
  EXPECT_NE(parseShard("4/3", &s), "");
  EXPECT_NE(parseShard("2of3", &s), "");
  EXPECT_NE(parseShard("2/x", &s), "");
  // A Slurm job array's task 7 of tasks 5-8 is shard 3/4.
  setenv("SLURM_ARRAY_TASK_ID", "7", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "5", 1);
  EXPECT_EQ(parseShard("slurm", &s), "");
  EXPECT_EQ(s.shard_index, 3);
  EXPECT_EQ(s.shard_count, 4);
  unsetenv("SLURM_ARRAY_TASK_ID");
  EXPECT_NE(parseShard("slurm", &s).find("SLURM_ARRAY_TASK_ID"), std::string::npos);
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
}

TEST(FrameJob, ReportsFromZeroAndRunsEveryFrameInOrder) {
  test::TempDir dir;
  const auto dataset = fiveByTwo(dir);
  const auto frames = selectFrames(*dataset, {});
  Recorder progress;
  std::vector<FrameRef> seen;
  const FrameJobSummary summary = runFrameJob(*dataset, frames, {.label = "detecting"}, &progress,
                                              [&](const Frame& f, ProgressSink*) { seen.push_back({f.scene_id, f.im_id}); });
  EXPECT_TRUE(summary.complete());
  EXPECT_EQ(seen, frames);
  EXPECT_EQ(summary.done, frames);
  EXPECT_EQ(summary.seconds.size(), frames.size());
  ASSERT_EQ(progress.reports.size(), frames.size() + 1);
  EXPECT_EQ(progress.reports.front(), "detecting 0/10");
  EXPECT_EQ(progress.reports.back(), "detecting 10/10");
}

TEST(FrameJob, ABadFrameStopsTheRunOrIsSkippedWithKeepGoing) {
  test::TempDir dir;
  const auto dataset = fiveByTwo(dir);
  const auto frames = selectFrames(*dataset, {.scenes = {dataset->sceneIds()[0]}});
  // The third frame's depth image is truncated on disk.
  const fs::path depth = bop::SceneLayout{dir / "set" / "test" / bop::id6(frames[2].scene_id)}.depth(frames[2].im_id);
  ASSERT_TRUE(fs::exists(depth)) << depth;
  fs::resize_file(depth, 40);
  auto count = [](size_t* n) { return [n](const Frame&, ProgressSink*) { ++*n; }; };
  size_t ran = 0;
  const FrameJobSummary stopped = runFrameJob(*dataset, frames, {}, nullptr, count(&ran));
  EXPECT_FALSE(stopped.complete());
  EXPECT_EQ(ran, 2u);
  EXPECT_EQ(stopped.done.size(), 2u);
  EXPECT_NE(stopped.stopped.find("image " + std::to_string(frames[2].im_id)), std::string::npos) << stopped.stopped;
  EXPECT_NE(stopped.stopped.find(depth.filename().string()), std::string::npos) << stopped.stopped;
  ran = 0;
  const FrameJobSummary kept = runFrameJob(*dataset, frames, {.keep_going = true}, nullptr, count(&ran));
  EXPECT_TRUE(kept.complete());
  EXPECT_EQ(ran, 4u);
  ASSERT_EQ(kept.skipped.size(), 1u);
  EXPECT_NE(kept.skipped[0].find(depth.filename().string()), std::string::npos) << kept.skipped[0];
  // A missing depth image: the frame has no depth, which the detector needs; skipped too.
  fs::remove(depth);
  const FrameJobSummary missing = runFrameJob(*dataset, frames, {.keep_going = true}, nullptr, count(&ran));
  EXPECT_EQ(missing.skipped.size(), 1u);
}

TEST(FrameJob, CancelInsideAFrameEndsTheRunKeepingTheFramesDone) {
  test::TempDir dir;
  const auto dataset = fiveByTwo(dir);
  const auto frames = selectFrames(*dataset, {});
  Recorder progress;
  const FrameJobSummary summary = runFrameJob(*dataset, frames, {}, &progress, [&](const Frame& f, ProgressSink* sink) {
    if (f.im_id == frames[3].im_id && f.scene_id == frames[3].scene_id) {
      progress.cancel = true;
      reportProgress(sink, "inside", 1, 2);  // the work polls its sink, as the detector does
    }
  });
  EXPECT_TRUE(summary.cancelled);
  EXPECT_FALSE(summary.complete());
  EXPECT_EQ(summary.done.size(), 3u);
  EXPECT_NE(progress.reports.back(), "frames 10/10");
}

}  // namespace
}  // namespace lchf
