#include "dataset/frame_list.h"

#include <climits>

#include "dataset/json_fields.h"

namespace lchf {
namespace {

using json_fields::Cursor;
using json_fields::json;

constexpr const char* kFormat = "lchf-frame-list";
constexpr int kVersion = 1;

int intIn(const Cursor& c, long low, long high) {
  const long v = c.integer();
  if (v < low || v > high) c.fail(ErrorKind::kInvalidValue, "must be " + std::to_string(low) + " to " + std::to_string(high));
  return static_cast<int>(v);
}

}  // namespace

std::filesystem::path frameListPathFor(const std::filesystem::path& results_csv) {
  return std::filesystem::path(results_csv.string() + ".frames.json");
}

void writeFrameList(const std::filesystem::path& path, const FrameList& list) {
  auto toJson = [](const std::vector<FrameRef>& refs) {
    json out = json::array();
    for (const FrameRef& f : refs) out.push_back({f.scene_id, f.im_id});
    return out;
  };
  json_fields::writeJsonAtomically(path, {{"format", kFormat},
                                          {"version", kVersion},
                                          {"shard", {list.shard_index, list.shard_count}},
                                          {"complete", list.complete},
                                          {"frames", toJson(list.frames)},
                                          {"skipped", toJson(list.skipped)}});
}

FrameList readFrameList(const std::filesystem::path& path) {
  const json doc = json_fields::parseFile(path);
  const Cursor root(path, doc);
  root.requireObject();
  const Cursor format = root.field("format");
  if (!format.node().is_string() || format.node().get<std::string>() != kFormat)
    format.fail(ErrorKind::kInvalidValue, std::string("not a frame list (expected \"") + kFormat + "\")");
  if (root.field("version").integer() != kVersion) root.field("version").fail(ErrorKind::kInvalidValue, "unknown version");
  FrameList list;
  const Cursor shard = root.field("shard");
  if (shard.arraySize() != 2) shard.fail(ErrorKind::kWrongCount, "must be [K, N]");
  list.shard_count = intIn(shard.element(1), 1, 1000000);
  list.shard_index = intIn(shard.element(0), 1, list.shard_count);
  const Cursor complete = root.field("complete");
  if (!complete.node().is_boolean()) complete.fail(ErrorKind::kWrongType, "must be true or false");
  list.complete = complete.node().get<bool>();
  auto refs = [](const Cursor& array) {
    std::vector<FrameRef> out;
    for (size_t i = 0; i < array.arraySize(); ++i) {
      const Cursor f = array.element(i);
      if (f.arraySize() != 2) f.fail(ErrorKind::kWrongCount, "must be [scene_id, im_id]");
      out.push_back({intIn(f.element(0), 0, INT_MAX), intIn(f.element(1), 0, INT_MAX)});
    }
    return out;
  };
  list.frames = refs(root.field("frames"));
  list.skipped = refs(root.field("skipped"));
  return list;
}

}  // namespace lchf
