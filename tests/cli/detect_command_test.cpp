// `lchf detect` over a dataset: Ctrl+C stops it inside a frame (between its objects and rounds),
// a frame that cannot be read stops it or is skipped (--keep-going), the results of the frames
// done are written as a complete file either way; a run split into shards (--shard K/N) and put
// back together by `lchf merge` equals the unsharded run.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>

#include "dataset/dataset.h"
#include "dataset/images.h"
#include "lchf/forest_io.h"
#include "synth/scene_generator.h"
#include "test_support.h"

namespace lchf {
namespace fs = std::filesystem;

namespace {

// A generated set of joysticks (object 4) in `dir`/set and a small forest for them in
// `dir`/joystick.lchf.
std::shared_ptr<const Dataset> joystickSet(const fs::path& dir, int frames, int instances, uint64_t seed) {
  synth::SceneGeneratorOptions scenes;
  scenes.object_ids = {4};
  scenes.frames_per_scene = frames;
  scenes.instances_per_object = instances;
  scenes.seed = seed;
  synth::generateDataset(dir / "set", scenes);
  auto dataset = Dataset::open(dir / "set");
  detector::saveForest(dir / "joystick.lchf", test::smallForest(*dataset->model(4), 4));
  return dataset;
}

// `prefix lchf detect` on that set and forest with `extra` options, writing `csv`; stdout and
// stderr go to `log`, whose text is returned in `text`. Returns std::system's status.
int runDetect(const fs::path& dir, const std::string& prefix, const std::string& extra, const fs::path& csv, const fs::path& log,
              std::string* text) {
  const std::string command = prefix + std::string(LCHF_LCHF_BINARY) + " detect --dataset " + (dir / "set").string() +
                              " --forest " + (dir / "joystick.lchf").string() + " --out " + csv.string() + " " + extra + " > " +
                              log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  text->assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return status;
}

}  // namespace

TEST(DetectCommand, CtrlCStopsWithinTheFrameAndWritesTheFramesDone) {
  test::TempDir dir;
  // 30 frames: the default (accurate) detector takes 0.3 s per frame of this set once the
  // joystick's pose-search table is cached (an earlier test of the process builds it), so the
  // run lasts about 9 s (8 frames were done within the 3 s once the detector got faster).
  // SIGINT after two seconds, by `timeout`, as a terminal's Ctrl+C would send it.
  joystickSet(dir.path(), 30, 2, 3);
  const fs::path csv = dir / "out.csv";
  std::string text;
  const auto start = std::chrono::steady_clock::now();
  const int status = runDetect(dir.path(), "timeout -s INT 2 ", "", csv, dir / "log.txt", &text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(text.find("cancelled after"), std::string::npos) << text;
  // The log is a file, not a terminal: the progress comes as whole lines, no carriage returns.
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_NE(text.find("detecting 0/30 (0%)"), std::string::npos) << text;
  EXPECT_EQ(text.find("30 frames"), std::string::npos) << "ran to the end: " << text;
  // A complete results file (its header at least) for the frames done.
  ASSERT_TRUE(fs::exists(csv));
  std::ifstream results(csv);
  std::string header;
  std::getline(results, header);
  EXPECT_EQ(header.rfind("scene_id,im_id,obj_id", 0), 0u) << header;
  // Stopped inside the first frames, not after all thirty (generous for slow machines).
  EXPECT_LT(seconds, 60.0);
}

// One frame whose depth image is of another size: without --keep-going the run stops there with
// an error naming the file and writes the frames done; with it, the frame is reported and
// skipped and every other frame is detected.
TEST(DetectCommand, AFrameOfAnotherSizeStopsTheRunOrIsSkippedWithKeepGoing) {
  test::TempDir dir;
  const auto dataset = joystickSet(dir.path(), 3, 1, 5);
  const fs::path bad_depth = dataset->scene(0)->layout.depth(1);
  writeDepthImage(bad_depth, cv::Mat(240, 320, CV_32F, cv::Scalar(800.0f)), 0.1);
  auto run = [&](const std::string& extra, const fs::path& csv, std::string* log_text) {
    const int status = runDetect(dir.path(), "", "--preset fast " + extra, csv, dir / (csv.stem().string() + ".log"), log_text);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  auto imagesIn = [](const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::set<int> ids;
    while (std::getline(in, line)) ids.insert(std::stoi(line.substr(line.find(',') + 1)));
    return ids;
  };
  std::string text;
  EXPECT_EQ(run("", dir / "stopped.csv", &text), 2);
  EXPECT_NE(text.find(bad_depth.string()), std::string::npos) << text;
  EXPECT_NE(text.find("error: scene 0 image 1"), std::string::npos) << text;
  ASSERT_TRUE(fs::exists(dir / "stopped.csv"));  // frame 0's results, complete
  EXPECT_EQ(imagesIn(dir / "stopped.csv").count(1), 0u);
  EXPECT_EQ(imagesIn(dir / "stopped.csv").count(2), 0u);
  EXPECT_EQ(run("--keep-going", dir / "kept.csv", &text), 0);
  EXPECT_NE(text.find("skipped scene 0 image 1"), std::string::npos) << text;
  EXPECT_NE(text.find("1 frame(s) skipped"), std::string::npos) << text;
  const std::set<int> kept = imagesIn(dir / "kept.csv");
  EXPECT_EQ(kept.count(1), 0u);
  EXPECT_EQ(kept.count(2), 1u) << "the frame after the bad one was detected";
}

namespace {

// The results' rows without the time column, in order.
std::vector<std::string> rowsWithoutTime(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

int exitCode(const std::string& command, std::string* text, const fs::path& log) {
  const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  text->assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(DetectCommand, ShardsMergeIntoTheUnshardedRunAndMergeRefusesIncompleteSets) {
  test::TempDir dir;
  joystickSet(dir.path(), 5, 2, 9);
  std::string text;
  ASSERT_EQ(WEXITSTATUS(runDetect(dir.path(), "", "--preset fast", dir / "all.csv", dir / "all.log", &text)), 0) << text;
  const std::vector<std::string> unsharded = rowsWithoutTime(dir / "all.csv");
  ASSERT_GT(unsharded.size(), 3u) << "the forest should find joysticks";
  const std::string merge = std::string(LCHF_LCHF_BINARY) + " merge --dataset " + (dir / "set").string();
  for (int n : {1, 2, 3}) {
    std::string parts;
    for (int k = 1; k <= n; ++k) {
      const fs::path part = dir / ("s" + std::to_string(k) + "_" + std::to_string(n) + ".csv");
      ASSERT_EQ(WEXITSTATUS(runDetect(dir.path(), "", "--preset fast --shard " + std::to_string(k) + "/" + std::to_string(n), part,
                                      dir / "part.log", &text)), 0) << text;
      parts += " " + part.string();
    }
    const fs::path merged = dir / ("merged" + std::to_string(n) + ".csv");
    ASSERT_EQ(exitCode(merge + " --out " + merged.string() + parts, &text, dir / "merge.log"), 0) << text;
    EXPECT_EQ(rowsWithoutTime(merged), unsharded) << n << " shards";
  }
  const std::string s13 = (dir / "s1_3.csv").string(), s23 = (dir / "s2_3.csv").string();
  // A shard missing, a shard given twice.
  EXPECT_NE(exitCode(merge + " --out " + (dir / "x.csv").string() + " " + s13 + " " + s23, &text, dir / "merge.log"), 0);
  EXPECT_NE(text.find("shard 3/3 is missing"), std::string::npos) << text;
  EXPECT_NE(exitCode(merge + " --out " + (dir / "x.csv").string() + " " + s13 + " " + s13 + " " + s23, &text, dir / "merge.log"), 0);
  EXPECT_NE(text.find("given twice"), std::string::npos) << text;
  // A part whose header has two columns swapped (with its frame list).
  {
    std::ifstream in(s13);
    std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(dir / "swapped.csv");
    out << "im_id,scene_id" << rest.substr(rest.find(',', rest.find(',') + 1));
  }
  fs::copy_file(s13 + ".frames.json", (dir / "swapped.csv").string() + ".frames.json");
  EXPECT_NE(exitCode(merge + " --out " + (dir / "x.csv").string() + " " + (dir / "swapped.csv").string() + " " + s23 + " " +
                         (dir / "s3_3.csv").string(), &text, dir / "merge.log"), 0);
  EXPECT_NE(text.find("swapped.csv"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir / "x.csv")) << "nothing written when the parts do not fit";
}

}  // namespace lchf
