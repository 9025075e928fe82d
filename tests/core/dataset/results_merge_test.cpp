// lchf merge's checks (dataset/results_merge.h) on hand-made shards of a six-frame run: each
// way the shards can fail to make up the run is refused with the part and the problem named.
#include "dataset/results_merge.h"

#include <gtest/gtest.h>

#include "dataset/frame_list.h"
#include "test_support.h"
#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

const std::vector<FrameRef> kRun = {{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}};

ResultRow rowOf(const FrameRef& f, int obj_id, double score) {
  return {f.scene_id, f.im_id, obj_id, score, Rigid3d(Eigen::Matrix3d::Identity(), {1.0 * obj_id, 2, 800}), 0.5};
}

// Shard k of n of kRun (every n-th frame from the k-th), a detection in every frame but {0, 2}.
fs::path writeShard(const fs::path& dir, int k, int n, bool complete = true) {
  FrameList list{{}, {}, k, n, complete};
  std::vector<ResultRow> rows;
  for (size_t i = static_cast<size_t>(k - 1); i < kRun.size(); i += static_cast<size_t>(n)) {
    list.frames.push_back(kRun[i]);
    if (!(kRun[i] == FrameRef{0, 2})) rows.push_back(rowOf(kRun[i], 3, 0.9 - 0.1 * static_cast<double>(i)));
  }
  const fs::path csv = dir / ("s" + std::to_string(k) + "_" + std::to_string(n) + ".csv");
  writeResultsCsv(csv, rows);
  writeFrameList(frameListPathFor(csv), list);
  return csv;
}

std::string failure(const std::vector<FrameRef>& expected, const std::vector<fs::path>& parts) {
  try {
    mergeResults(expected, parts);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(ResultsMerge, ShardsGiveTheRowsInTheRunsOrder) {
  test::TempDir dir;
  const auto lines = mergeResults(kRun, {writeShard(dir.path(), 2, 2), writeShard(dir.path(), 1, 2)});
  writeMergedResults(dir / "merged.csv", lines);
  const auto rows = readResultsCsv(dir / "merged.csv");
  ASSERT_EQ(rows.size(), 5u);
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_GT(rows[i - 1].score, rows[i].score);  // kRun's order
  // Every byte of a row as its part has it.
  EXPECT_EQ(lines[0], resultsCsvRowLines(dir / "s1_2.csv")[0]);
  const auto list = readFrameList(frameListPathFor(dir / "s1_2.csv"));
  EXPECT_EQ(list.shard_index, 1);
  EXPECT_EQ(list.shard_count, 2);
  EXPECT_EQ(list.frames.size(), 3u);
}

TEST(ResultsMerge, RefusesEveryWayTheShardsDoNotMakeUpTheRun) {
  test::TempDir dir;
  const fs::path a = writeShard(dir.path(), 1, 2), b = writeShard(dir.path(), 2, 2);
  EXPECT_NE(failure(kRun, {a}).find("shard 2/2 is missing"), std::string::npos);
  EXPECT_NE(failure(kRun, {a, a, b}).find("given twice"), std::string::npos);
  EXPECT_NE(failure(kRun, {a, writeShard(dir.path(), 2, 3)}).find("split into 3"), std::string::npos);
  // A frame the run does not hold; a frame of the run no part ran.
  EXPECT_NE(failure({kRun.begin(), kRun.end() - 1}, {a, b}).find("scene 1 image 2 is not one of the frames"), std::string::npos);
  std::vector<FrameRef> more = kRun;
  more.push_back({2, 0});
  EXPECT_NE(failure(more, {a, b}).find("scene 2 image 0 is in no part"), std::string::npos);
  // A cancelled shard.
  const fs::path cancelled = writeShard(dir.path() / "c", 2, 2, false);
  EXPECT_NE(failure(kRun, {a, cancelled}).find("did not finish"), std::string::npos);
  // The same frame in two parts (b's list claims one of a's frames too).
  FrameList claims = readFrameList(frameListPathFor(b));
  claims.frames.push_back(kRun[0]);
  fs::create_directories(dir / "d");
  fs::copy_file(b, dir / "d" / "b.csv");
  writeFrameList(frameListPathFor(dir / "d" / "b.csv"), claims);
  EXPECT_NE(failure(kRun, {a, dir / "d" / "b.csv"}).find("scene 0 image 0 was run by"), std::string::npos);
  // A row of a frame its list does not hold; a row twice.
  std::vector<ResultRow> rows = readResultsCsv(a);
  rows.push_back(rowOf(kRun[1], 3, 0.2));
  writeResultsCsv(dir / "d" / "a.csv", rows);
  fs::copy_file(frameListPathFor(a), frameListPathFor(dir / "d" / "a.csv"));
  EXPECT_NE(failure(kRun, {dir / "d" / "a.csv", b}).find("which its frame list does not hold"), std::string::npos);
  rows.pop_back();
  rows.push_back(rows.front());
  writeResultsCsv(dir / "d" / "a.csv", rows);
  EXPECT_NE(failure(kRun, {dir / "d" / "a.csv", b}).find("the same detection twice"), std::string::npos);
  // No frame list beside a part.
  fs::remove(frameListPathFor(dir / "d" / "a.csv"));
  EXPECT_NE(failure(kRun, {dir / "d" / "a.csv", b}).find("no frame list"), std::string::npos);
}

}  // namespace
}  // namespace lchf
