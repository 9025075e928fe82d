#pragma once
// The shards of one `lchf synth` run (SceneGeneratorOptions::shard_index/shard_count), each
// written into a folder of its own (on a cluster, by the tasks of a job array), put back together
// into the dataset the unsharded run writes, byte for byte.
#include <filesystem>
#include <vector>

#include "synth/scene_generator.h"

namespace lchf::synth {

// What a sharded run writes beside its scenes (synth_shard.json): which shard of how many, of
// how many scenes. The merge checks the parts against it.
void writeShardRecord(const std::filesystem::path& dataset, const SceneGeneratorOptions& options);

struct ShardMergeSummary {
  int shards = 0, scenes = 0, files = 0;
};

// Every scene of every part, the files they share (models/, models_eval/, camera.json: they
// must be identical in every part) and test_targets_bop19.json of all the scenes, into `out`,
// which must not exist (built beside it and renamed when complete; nothing is left on failure).
// Throws DataError naming the part and the problem: not a shard, shards of different runs (other
// N, scene count or shared files), a shard missing or given twice, a scene missing.
ShardMergeSummary mergeGeneratedShards(const std::vector<std::filesystem::path>& parts, const std::filesystem::path& out);

}  // namespace lchf::synth
