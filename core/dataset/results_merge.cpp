#include "dataset/results_merge.h"

#include <map>
#include <set>
#include <tuple>

#include "dataset/frame_list.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace {

using Key = std::pair<int, int>;  // (scene, image)

std::string where(const Key& k) { return "scene " + std::to_string(k.first) + " image " + std::to_string(k.second); }

// Every field but the time: two shards never give the same detection twice.
auto rowFields(const ResultRow& r) {
  const Eigen::Matrix3d& R = r.cam_from_model.rotation;
  const Eigen::Vector3d& t = r.cam_from_model.translation;
  return std::make_tuple(r.scene_id, r.im_id, r.obj_id, r.score, R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                         R(2, 1), R(2, 2), t.x(), t.y(), t.z());
}

}  // namespace

std::vector<std::string> mergeResults(const std::vector<FrameRef>& expected, const std::vector<std::filesystem::path>& parts) {
  if (parts.empty()) throw DataError(ErrorKind::kMissingFile, "", "", "no results to merge");
  std::set<Key> wanted;
  for (const FrameRef& f : expected) wanted.insert({f.scene_id, f.im_id});
  std::map<Key, std::filesystem::path> owner;    // the part that ran each frame
  std::map<Key, std::vector<std::string>> by_frame;  // the rows' text
  std::map<int, std::filesystem::path> shards;   // index -> part
  int count = 0;
  for (const std::filesystem::path& part : parts) {
    const std::filesystem::path list_path = frameListPathFor(part);
    if (!std::filesystem::exists(list_path))
      throw DataError(ErrorKind::kMissingFile, list_path, "",
                      "no frame list beside " + part.filename().string() + " (lchf detect and lchf baseline write one)");
    const FrameList list = readFrameList(list_path);
    if (!list.complete)
      throw DataError(ErrorKind::kInvalidValue, list_path, "complete",
                      "the run of shard " + std::to_string(list.shard_index) + "/" + std::to_string(list.shard_count) +
                          " did not finish (cancelled or stopped at a bad frame): run it again");
    if (count == 0) count = list.shard_count;
    if (list.shard_count != count)
      throw DataError(ErrorKind::kInvalidValue, list_path, "shard",
                      "a shard of a split into " + std::to_string(list.shard_count) + ", the others of " + std::to_string(count));
    if (auto [it, fresh] = shards.emplace(list.shard_index, part); !fresh)
      throw DataError(ErrorKind::kInvalidValue, list_path, "shard",
                      "shard " + std::to_string(list.shard_index) + "/" + std::to_string(count) + " given twice (also " +
                          it->second.string() + ")");
    std::set<Key> ran;
    std::vector<FrameRef> covered = list.frames;  // a skipped frame is covered too: no rows, as unsharded
    covered.insert(covered.end(), list.skipped.begin(), list.skipped.end());
    for (const FrameRef& f : covered) {
      const Key k{f.scene_id, f.im_id};
      if (!wanted.count(k))
        throw DataError(ErrorKind::kInvalidValue, list_path, "frames", where(k) + " is not one of the frames to merge");
      if (auto [it, fresh] = owner.emplace(k, part); !fresh)
        throw DataError(ErrorKind::kInvalidValue, list_path, "frames", where(k) + " was run by " + it->second.string() + " too");
      by_frame[k];  // a frame without detections is done too
    }
    for (const FrameRef& f : list.frames) ran.insert({f.scene_id, f.im_id});
    std::set<decltype(rowFields(ResultRow{}))> seen;
    const std::vector<ResultRow> rows = readResultsCsv(part);  // its own errors name the file and line
    const std::vector<std::string> lines = resultsCsvRowLines(part);
    for (size_t i = 0; i < rows.size(); ++i) {
      const ResultRow& r = rows[i];
      const Key k{r.scene_id, r.im_id};
      const std::string line = "line " + std::to_string(i + 2);
      if (!ran.count(k))
        throw DataError(ErrorKind::kInvalidValue, part, line, "a row of " + where(k) + ", which its frame list does not hold");
      if (!seen.insert(rowFields(r)).second)
        throw DataError(ErrorKind::kInvalidValue, part, line, "the same detection twice");
      by_frame[k].push_back(lines.at(i));
    }
  }
  for (int k = 1; k <= count; ++k) {
    if (!shards.count(k))
      throw DataError(ErrorKind::kMissingFile, "", "", "shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
  }
  std::vector<std::string> merged;
  for (const FrameRef& f : expected) {
    const auto it = by_frame.find({f.scene_id, f.im_id});
    if (it == by_frame.end())
      throw DataError(ErrorKind::kMissingFile, "", "", where({f.scene_id, f.im_id}) + " is in no part (its shard did not run it)");
    merged.insert(merged.end(), it->second.begin(), it->second.end());
  }
  return merged;
}

void writeMergedResults(const std::filesystem::path& path, const std::vector<std::string>& lines) {
  std::string text = std::string(kResultsCsvHeader) + "\n";
  for (const std::string& line : lines) text += line + "\n";
  writeFileAtomically(path, text);
}

}  // namespace lchf
