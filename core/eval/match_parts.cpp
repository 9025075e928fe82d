#include "eval/match_parts.h"

#include <algorithm>
#include <set>

#include "dataset/json_fields.h"
#include "util/error.h"

namespace lchf::eval {
namespace fs = std::filesystem;
using json_fields::Cursor;
using json_fields::json;

namespace {

constexpr const char* kFormat = "lchf-eval-matches";

json optionsToJson(const MatchOptions& o) {
  return {{"k_m", o.k_m},
          {"min_visib_fract", o.min_visib_fract},
          {"metric", o.metric == PoseMetric::kVsd ? "vsd" : "add"},
          {"vsd_delta_mm", o.vsd.delta_mm},
          {"vsd_tau_mm", o.vsd.tau_mm},
          {"vsd_threshold", o.vsd.threshold}};
}

MatchOptions optionsFromJson(const Cursor& c) {
  MatchOptions o;
  o.k_m = c.field("k_m").number();
  o.min_visib_fract = c.field("min_visib_fract").number();
  const Cursor metric = c.field("metric");
  if (!metric.node().is_string() || (metric.node() != "add" && metric.node() != "vsd")) {
    metric.fail(ErrorKind::kInvalidValue, "must be \"add\" or \"vsd\"");
  }
  o.metric = metric.node() == "vsd" ? PoseMetric::kVsd : PoseMetric::kAddAdi;
  o.vsd.delta_mm = c.field("vsd_delta_mm").number();
  o.vsd.tau_mm = c.field("vsd_tau_mm").number();
  o.vsd.threshold = c.field("vsd_threshold").number();
  return o;
}

bool sameOptions(const MatchOptions& a, const MatchOptions& b) {
  return optionsToJson(a) == optionsToJson(b);
}

int readCount(const Cursor& c) {
  const long v = c.integer();
  if (v < 0 || v > 100000000) c.fail(ErrorKind::kInvalidValue, "must be 0 to 100000000");
  return static_cast<int>(v);
}

}  // namespace

void writeMatchPart(const fs::path& path, const MatchPart& part) {
  json images = json::array();
  for (const ImageMatches& image : part.images) {
    json objects = json::array();
    for (const auto& [obj_id, m] : image.objects) {
      json detections = json::array();
      for (const MatchedDetection& d : m.detections) {
        detections.push_back({d.detection.score, d.true_positive, d.dont_care, d.error_mm});
      }
      objects.push_back({{"obj_id", obj_id}, {"relevant_gt", m.relevant_gt}, {"detections", std::move(detections)}});
    }
    images.push_back({{"scene_id", image.scene_id},
                      {"im_id", image.im_id},
                      {"time", image.time_s ? json(*image.time_s) : json(nullptr)},
                      {"objects", std::move(objects)}});
  }
  json_fields::writeJsonAtomically(path, {{"format", kFormat},
                                          {"shard_index", part.shard_index},
                                          {"shard_count", part.shard_count},
                                          {"total_images", part.total_images},
                                          {"results_file", part.results_file},
                                          {"all_images", part.all_gt_images},
                                          {"options", optionsToJson(part.options)},
                                          {"images", std::move(images)}});
}

MatchPart readMatchPart(const fs::path& path) {
  const json root = json_fields::parseFile(path);
  const Cursor top(path, root);
  top.requireObject();
  if (!top.has("format") || root["format"] != kFormat) {
    top.fail(ErrorKind::kInvalidValue, "not the matches of a sharded lchf eval (--shard K/N --matches-out)");
  }
  MatchPart part;
  part.shard_index = readCount(top.field("shard_index"));
  part.shard_count = readCount(top.field("shard_count"));
  if (part.shard_count < 1 || part.shard_index < 1 || part.shard_index > part.shard_count) {
    top.field("shard_index").fail(ErrorKind::kInvalidValue, "shard K/N needs 1 <= K <= N");
  }
  part.total_images = readCount(top.field("total_images"));
  const Cursor results = top.field("results_file");
  if (!results.node().is_string()) results.fail(ErrorKind::kWrongType, "must be a string");
  part.results_file = results.node().get<std::string>();
  const Cursor all = top.field("all_images");
  if (!all.node().is_boolean()) all.fail(ErrorKind::kWrongType, "must be true or false");
  part.all_gt_images = all.node().get<bool>();
  part.options = optionsFromJson(top.field("options"));
  const Cursor images = top.field("images");
  for (size_t i = 0; i < images.arraySize(); ++i) {
    const Cursor c = images.element(i);
    c.requireObject();
    ImageMatches image;
    image.scene_id = readCount(c.field("scene_id"));
    image.im_id = readCount(c.field("im_id"));
    if (!c.field("time").node().is_null()) image.time_s = c.field("time").number();
    const Cursor objects = c.field("objects");
    for (size_t j = 0; j < objects.arraySize(); ++j) {
      const Cursor o = objects.element(j);
      o.requireObject();
      const int obj_id = readCount(o.field("obj_id"));
      ImageMatch m;
      m.relevant_gt = readCount(o.field("relevant_gt"));
      const Cursor detections = o.field("detections");
      for (size_t k = 0; k < detections.arraySize(); ++k) {
        const Cursor d = detections.element(k);
        if (d.arraySize() != 4) d.fail(ErrorKind::kWrongCount, "must be [score, true_positive, dont_care, error]");
        MatchedDetection md;
        md.detection.scene_id = image.scene_id, md.detection.im_id = image.im_id, md.detection.obj_id = obj_id;
        md.detection.score = d.element(0).number();
        if (!d.element(1).node().is_boolean() || !d.element(2).node().is_boolean()) {
          d.fail(ErrorKind::kWrongType, "true_positive and dont_care must be true or false");
        }
        md.true_positive = d.element(1).node().get<bool>();
        md.dont_care = d.element(2).node().get<bool>();
        md.error_mm = d.element(3).number();
        m.detections.push_back(md);
      }
      if (!image.objects.emplace(obj_id, std::move(m)).second) o.field("obj_id").fail(ErrorKind::kInvalidValue, "object given twice");
    }
    part.images.push_back(std::move(image));
  }
  return part;
}

MatchPart mergeMatchParts(const std::vector<fs::path>& files) {
  if (files.empty()) throw std::invalid_argument("no part to merge");
  std::vector<MatchPart> parts;
  for (const fs::path& f : files) parts.push_back(readMatchPart(f));
  const MatchPart& first = parts.front();
  std::set<int> shards;
  std::set<std::pair<int, int>> seen;
  std::vector<ImageMatches> images;
  for (size_t i = 0; i < parts.size(); ++i) {
    const MatchPart& p = parts[i];
    if (p.shard_count != first.shard_count || p.total_images != first.total_images || p.results_file != first.results_file ||
        p.all_gt_images != first.all_gt_images || !sameOptions(p.options, first.options)) {
      throw DataError(ErrorKind::kInvalidValue, files[i], "",
                      "a part of another evaluation (its shard count, options, results file or image count differ from " +
                          files[0].string() + "'s)");
    }
    if (!shards.insert(p.shard_index).second) {
      throw DataError(ErrorKind::kInvalidValue, files[i], "", "shard " + std::to_string(p.shard_index) + " is given twice");
    }
    for (const ImageMatches& image : p.images) {
      if (!seen.insert({image.scene_id, image.im_id}).second) {
        throw DataError(ErrorKind::kInvalidValue, files[i], "",
                        "scene " + std::to_string(image.scene_id) + " image " + std::to_string(image.im_id) +
                            " is judged by two parts");
      }
      images.push_back(image);
    }
  }
  for (int k = 1; k <= first.shard_count; ++k) {
    if (!shards.count(k)) {
      throw DataError(ErrorKind::kMissingFile, files[0], "",
                      "shard " + std::to_string(k) + " of " + std::to_string(first.shard_count) + " is missing");
    }
  }
  if (static_cast<int>(images.size()) != first.total_images) {
    throw DataError(ErrorKind::kInvalidValue, files[0], "",
                    "the parts judge " + std::to_string(images.size()) + " images, the run " +
                        std::to_string(first.total_images) + " (a part was cut short)");
  }
  std::sort(images.begin(), images.end(), [](const ImageMatches& a, const ImageMatches& b) {
    return std::pair(a.scene_id, a.im_id) < std::pair(b.scene_id, b.im_id);
  });
  MatchPart whole = first;
  whole.shard_index = whole.shard_count = 1;
  whole.images = std::move(images);
  return whole;
}

}  // namespace lchf::eval
