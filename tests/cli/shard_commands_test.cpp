// The sharded runs of `lchf synth` (--shard K/N, --merge) and `lchf train --all-objects
// --shard K/N` from the command line, as the tasks of a job array run them.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <fstream>
#include <iterator>

#include "lchf/forest_io.h"
#include "cli_runner.h"
#include "test_support.h"

namespace lchf {
namespace {
namespace fs = std::filesystem;

int run(const std::string& arguments, const fs::path& log, std::string* text) { return test::runLchf(arguments, log, text); }

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ShardCommands, SynthShardsMergeIntoTheUnshardedDatasetAndTrainShardsCoverEveryObjectOnce) {
  test::TempDir dir;
  std::string out;
  const std::string synth = "synth --objects 1 2 3 --instances 1 --distractors 1 --scenes 2 --frames 1 --seed 4 --out ";
  ASSERT_EQ(run(synth + (dir / "whole").string(), dir / "s.log", &out), 0) << out;
  ASSERT_EQ(run(synth + (dir / "p1").string() + " --shard 1/2", dir / "s1.log", &out), 0) << out;
  ASSERT_EQ(run(synth + (dir / "p2").string() + " --shard 2/2", dir / "s2.log", &out), 0) << out;
  ASSERT_EQ(run("synth --out " + (dir / "merged").string() + " --merge " + (dir / "p1").string() + " " + (dir / "p2").string(),
                dir / "m.log", &out), 0) << out;
  EXPECT_NE(out.find("merged 2 shard(s)"), std::string::npos) << out;
  for (const char* f : {"test_targets_bop19.json", "camera.json", "models/models_info.json", "test/000001/scene_gt.json",
                        "test/000000/depth/000000.png"}) {
    EXPECT_EQ(bytes(dir / "merged" / f), bytes(dir / "whole" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "merged" / "synth_shard.json"));
  // A shard missing: a clear error, nothing written.
  EXPECT_EQ(run("synth --out " + (dir / "half").string() + " --merge " + (dir / "p2").string(), dir / "h.log", &out), 2);
  EXPECT_NE(out.find("shard 1 of 2 is missing"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "half"));

  // Forests: objects 1 and 3 in shard 1 of 2, object 2 in shard 2, as the unsharded run.
  const std::string train = "train --dataset " + (dir / "whole").string() +
                            " --all-objects --trees 1 --level 0 --depth 6 --stride 16 --background-frames 0 --out ";
  ASSERT_EQ(run(train + (dir / "all").string(), dir / "t.log", &out), 0) << out;
  ASSERT_EQ(run(train + (dir / "f").string() + " --shard 1/2", dir / "t1.log", &out), 0) << out;
  ASSERT_EQ(run(train + (dir / "f").string() + " --shard 2/2", dir / "t2.log", &out), 0) << out;
  for (int obj_id : {1, 2, 3}) {
    const std::string name = "obj_00000" + std::to_string(obj_id) + ".lchf";
    ASSERT_TRUE(fs::exists(dir / "f" / name)) << name;
    EXPECT_EQ(detector::loadForest(dir / "f" / name).obj_id, obj_id);
    EXPECT_EQ(bytes(dir / "f" / name), bytes(dir / "all" / name)) << name << ": same training, same bytes";
  }
  EXPECT_NE(bytes(dir / "t1.log").find("trained 2 of the dataset's 3 object(s)"), std::string::npos);
  EXPECT_EQ(run(train + (dir / "g").string() + " --obj-id 1", dir / "t3.log", &out), 2);
  EXPECT_NE(out.find("give one of the two"), std::string::npos) << out;
}

}  // namespace
}  // namespace lchf
