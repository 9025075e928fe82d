#include "synth/shard_merge.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "dataset/json_fields.h"
#include "util/error.h"

namespace lchf::synth {
namespace fs = std::filesystem;
namespace {

constexpr const char* kRecord = "synth_shard.json";
constexpr const char* kTargets = "test_targets_bop19.json";

struct Part {
  fs::path dir;
  int index = 0, count = 0, scenes = 0;
  long frames = 0, seed = 0;  // of the run: shards of another run differ here (or in the shared files)
};

Part readPart(const fs::path& dir) {
  const fs::path record = dir / kRecord;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw DataError(ErrorKind::kMissingFile, dir, "", "not a folder");
  if (!fs::exists(record, ec)) {
    throw DataError(ErrorKind::kMissingFile, record, "", "not a shard of lchf synth (written by --shard K/N)");
  }
  const json_fields::json root = json_fields::parseFile(record);
  const json_fields::Cursor c(record, root);
  c.requireObject();
  Part p{dir, static_cast<int>(c.field("shard_index").integer()), static_cast<int>(c.field("shard_count").integer()),
         static_cast<int>(c.field("scenes").integer()), c.field("frames_per_scene").integer(), c.field("seed").integer()};
  if (p.count < 1 || p.count > 1000 || p.index < 1 || p.index > p.count) {
    c.fail(ErrorKind::kInvalidValue, "shard " + std::to_string(p.index) + " of " + std::to_string(p.count) + " is no shard");
  }
  if (p.scenes < p.count || p.scenes > 1000) c.field("scenes").fail(ErrorKind::kInvalidValue, "must be N to 1000");
  return p;
}

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(ErrorKind::kUnreadable, path, "", "cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The files every shard writes alike: all but the scenes, the record and the targets.
std::map<fs::path, std::string> sharedFiles(const fs::path& dir) {
  std::map<fs::path, std::string> files;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path relative = fs::relative(it->path(), dir);
    if (relative == "test") {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || relative == kRecord || relative == kTargets) continue;
    files[relative] = readBytes(it->path());
  }
  return files;
}

std::vector<int> scenesOf(const Part& p) {
  std::vector<int> ids;
  std::error_code ec;
  if (!fs::is_directory(p.dir / "test", ec)) return ids;
  for (const auto& entry : fs::directory_iterator(p.dir / "test")) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.size() != 6 || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    ids.push_back(std::stoi(name));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

void writeShardRecord(const fs::path& dataset, const SceneGeneratorOptions& options) {
  json_fields::writeJsonAtomically(dataset / kRecord, {{"shard_index", options.shard_index},
                                                       {"shard_count", options.shard_count},
                                                       {"scenes", options.scenes},
                                                       {"frames_per_scene", options.frames_per_scene},
                                                       {"seed", options.seed}});
}

ShardMergeSummary mergeGeneratedShards(const std::vector<fs::path>& parts, const fs::path& out) {
  if (parts.empty()) throw std::invalid_argument("no shard to merge");
  std::error_code ec;
  if (fs::exists(out, ec)) throw DataError(ErrorKind::kWriteFailed, out, "", "exists already: merge into a new folder");
  std::vector<Part> shards;
  for (const fs::path& dir : parts) shards.push_back(readPart(dir));
  const Part& first = shards.front();
  std::set<int> seen;
  for (const Part& p : shards) {
    if (p.count != first.count || p.scenes != first.scenes || p.frames != first.frames || p.seed != first.seed) {
      auto run = [](const Part& q) {
        return std::to_string(q.count) + " shards of " + std::to_string(q.scenes) + " scenes of " + std::to_string(q.frames) +
               " frames, seed " + std::to_string(q.seed);
      };
      throw DataError(ErrorKind::kInvalidValue, p.dir / kRecord, "",
                      "shard of another run (" + run(p) + "; " + first.dir.string() + ": " + run(first) + ")");
    }
    if (!seen.insert(p.index).second) {
      throw DataError(ErrorKind::kInvalidValue, p.dir / kRecord, "", "shard " + std::to_string(p.index) + " is given twice");
    }
  }
  for (int k = 1; k <= first.count; ++k) {
    if (!seen.count(k)) {
      throw DataError(ErrorKind::kMissingFile, first.dir, "",
                      "shard " + std::to_string(k) + " of " + std::to_string(first.count) + " is missing");
    }
  }
  const std::map<fs::path, std::string> shared = sharedFiles(first.dir);
  for (const Part& p : shards) {
    if (&p != &first && sharedFiles(p.dir) != shared) {
      throw DataError(ErrorKind::kInvalidValue, p.dir, "", "its models/ or camera.json differ from " + first.dir.string() +
                                                               "'s: shards of different runs");
    }
    std::vector<int> expected;
    for (int s = p.index - 1; s < p.scenes; s += p.count) expected.push_back(s);
    if (scenesOf(p) != expected) {
      throw DataError(ErrorKind::kMissingFile, p.dir / "test", "",
                      "shard " + std::to_string(p.index) + " of " + std::to_string(p.count) + " must hold scenes " +
                          std::to_string(expected.front()) + ", " + std::to_string(expected.front() + p.count) +
                          ", ... (incomplete: was it stopped?)");
    }
  }

  // Built beside `out`, renamed when complete.
  const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".merging");
  fs::remove_all(staging, ec);
  ShardMergeSummary summary;
  try {
    for (const auto& [relative, bytes] : shared) {
      fs::create_directories((staging / relative).parent_path());
      fs::copy_file(first.dir / relative, staging / relative);
      ++summary.files;
    }
    std::vector<bop::TestTarget> targets;
    for (int scene_id = 0; scene_id < first.scenes; ++scene_id) {
      const auto owner = std::find_if(shards.begin(), shards.end(), [&](const Part& s) { return s.index == scene_id % first.count + 1; });
      const fs::path from = owner->dir / "test" / bop::id6(scene_id);
      const fs::path to = staging / "test" / bop::id6(scene_id);
      fs::create_directories(to.parent_path());
      fs::copy(from, to, fs::copy_options::recursive);
      // The targets from the scene's own files, in scene order: what the unsharded run writes.
      const bop::SceneLayout layout{to};
      const std::vector<bop::TestTarget> scene_targets =
          bop::bop19Targets(scene_id, bop::readSceneGt(layout.sceneGt()), bop::readSceneGtInfo(layout.sceneGtInfo()));
      targets.insert(targets.end(), scene_targets.begin(), scene_targets.end());
      ++summary.scenes;
    }
    bop::writeTestTargets(staging / kTargets, targets);
    fs::rename(staging, out);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(staging, ec);
    throw DataError(ErrorKind::kWriteFailed, out, "", e.code().message());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  summary.shards = static_cast<int>(shards.size());
  return summary;
}

}  // namespace lchf::synth
