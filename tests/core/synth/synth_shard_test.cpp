// Sharded generation (lchf synth --shard K/N, synth/shard_merge.h): the shards of a run, merged,
// are the unsharded run's dataset byte for byte; the merge refuses a shard missing or given
// twice, shards of another run and a stopped shard, leaving nothing behind.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>

#include "synth/scene_generator.h"
#include "synth/shard_merge.h"
#include "test_support.h"
#include "util/error.h"

namespace lchf::synth {
namespace {
namespace fs = std::filesystem;

SceneGeneratorOptions small() {
  SceneGeneratorOptions o;
  o.object_ids = {1};
  o.instances_per_object = 1;
  o.distractors = 1;
  o.scenes = 3;
  o.frames_per_scene = 2;
  o.seed = 21;
  return o;
}

std::map<std::string, std::string> filesOf(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    files[fs::relative(entry.path(), dir).string()] = {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  return files;
}

std::vector<fs::path> shards(const fs::path& dir, int n, SceneGeneratorOptions o = small()) {
  std::vector<fs::path> parts;
  for (int k = 1; k <= n; ++k) {
    o.shard_index = k, o.shard_count = n;
    parts.push_back(dir / (std::to_string(k) + "-of-" + std::to_string(n)));
    generateDataset(parts.back(), o);
  }
  return parts;
}

TEST(SynthShards, TheMergedShardsAreTheUnshardedDatasetByteForByte) {
  test::TempDir dir;
  generateDataset(dir / "whole", small());
  const auto whole = filesOf(dir / "whole");
  EXPECT_GT(whole.size(), 20u);
  for (int n : {2, 3}) {
    const std::vector<fs::path> parts = shards(dir / "parts", n);
    const fs::path merged = dir / ("merged" + std::to_string(n));
    const ShardMergeSummary summary = mergeGeneratedShards(parts, merged);
    EXPECT_EQ(summary.shards, n);
    EXPECT_EQ(summary.scenes, 3);
    const auto got = filesOf(merged);
    ASSERT_EQ(got.size(), whole.size()) << n << " shards";
    for (const auto& [name, bytes] : whole) {
      ASSERT_TRUE(got.count(name)) << name;
      EXPECT_TRUE(got.at(name) == bytes) << name << " differs with " << n << " shards";
    }
  }
}

TEST(SynthShards, TheMergeRefusesMissingRepeatedForeignAndStoppedShardsAndLeavesNothing) {
  test::TempDir dir;
  const std::vector<fs::path> parts = shards(dir / "a", 3);
  auto expectRefused = [&](const std::vector<fs::path>& given, ErrorKind kind, const std::string& words) {
    try {
      mergeGeneratedShards(given, dir / "out");
      ADD_FAILURE() << "merged: " << words;
    } catch (const DataError& e) {
      EXPECT_EQ(e.kind(), kind) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(fs::exists(dir / ".out.merging"));
  };
  expectRefused({parts[0], parts[2]}, ErrorKind::kMissingFile, "shard 2 of 3 is missing");
  expectRefused({parts[0], parts[1], parts[1], parts[2]}, ErrorKind::kInvalidValue, "shard 2 is given twice");
  SceneGeneratorOptions other = small();
  other.seed = 22;
  const std::vector<fs::path> foreign = shards(dir / "b", 3, other);
  expectRefused({parts[0], foreign[1], parts[2]}, ErrorKind::kInvalidValue, "shard of another run");
  expectRefused({dir / "a"}, ErrorKind::kMissingFile, "not a shard");
  fs::remove_all(parts[1] / "test" / "000001");  // a shard stopped before its scene
  expectRefused(parts, ErrorKind::kMissingFile, "incomplete");
  // And `out` is never written over.
  fs::create_directories(dir / "taken");
  EXPECT_THROW(mergeGeneratedShards(shards(dir / "c", 1), dir / "taken"), DataError);
}

TEST(SynthShards, AShardOfMoreShardsThanScenesIsRefused) {
  SceneGeneratorOptions o = small();
  o.shard_index = 1, o.shard_count = 4;
  EXPECT_NE(o.validate().find("shard"), std::string::npos);
}

}  // namespace
}  // namespace lchf::synth
