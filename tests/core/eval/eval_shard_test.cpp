// A split evaluation (eval/match_parts.h, lchf eval --shard K/N --matches-out / --merge): the
// merged shards give the unsplit run's report exactly; the merge refuses a shard missing or
// given twice, parts of another evaluation and a part cut short.
#include <gtest/gtest.h>

#include <random>

#include "cli_runner.h"
#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "eval/evaluate.h"
#include "eval/match_parts.h"
#include "synth/scene_generator.h"
#include "test_support.h"
#include "util/error.h"

namespace lchf::eval {
namespace {
namespace fs = std::filesystem;

struct EvalRun {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  std::vector<ResultRow> results;
};

// Two scenes of three frames with two instances of two objects; detections near each truth
// (some too far to count), false ones, random scores.
EvalRun& run() {
  static EvalRun r = [] {
    EvalRun out;
    synth::SceneGeneratorOptions o;
    o.object_ids = {1, 2};
    o.instances_per_object = 2;
    o.scenes = 2;
    o.frames_per_scene = 3;
    o.seed = 17;
    synth::generateDataset(out.dir / "set", o);
    out.dataset = Dataset::open(out.dir / "set");
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> score(0.0, 1.0), offset(-25.0, 25.0);
    for (int scene_id : out.dataset->sceneIds()) {
      for (int im_id : out.dataset->scene(scene_id)->imageIds()) {
        const double time = 0.5 + score(rng);
        for (const GtInstance& g : out.dataset->scene(scene_id)->gt.at(im_id)) {
          Rigid3d pose = g.cam_from_model;
          pose.translation += Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
          out.results.push_back({scene_id, im_id, g.obj_id, score(rng), pose, time});
        }
        Rigid3d stray;
        stray.translation = {offset(rng), offset(rng), 700.0};
        out.results.push_back({scene_id, im_id, 1 + im_id % 2, score(rng), stray, time});
      }
    }
    writeResultsCsv(out.dir / "results.csv", out.results);
    return out;
  }();
  return r;
}

void expectSameReport(const EvaluationReport& a, const EvaluationReport& b, const std::string& what) {
  EXPECT_EQ(a.images, b.images) << what;
  EXPECT_EQ(a.median_time_s, b.median_time_s) << what;
  EXPECT_EQ(a.p90_time_s, b.p90_time_s) << what;
  ASSERT_EQ(a.objects.size(), b.objects.size()) << what;
  for (const auto& [obj_id, x] : a.objects) {
    const ObjectReport& y = b.objects.at(obj_id);
    EXPECT_EQ(x.pr.best_f1, y.pr.best_f1) << what << ", object " << obj_id;
    EXPECT_EQ(x.pr.best_threshold, y.pr.best_threshold) << what;
    EXPECT_EQ(x.pr.curve.size(), y.pr.curve.size()) << what;
    EXPECT_EQ(x.top1_correct, y.top1_correct) << what;
    EXPECT_EQ(x.images, y.images) << what;
    EXPECT_EQ(x.mean_tp_error_mm, y.mean_tp_error_mm) << what;
    EXPECT_EQ(x.symmetric, y.symmetric) << what;
  }
}

std::vector<fs::path> writeParts(const fs::path& dir, int n, const MatchOptions& options = {}) {
  std::vector<fs::path> files;
  for (int k = 1; k <= n; ++k) {
    MatchPart part;
    part.shard_index = k, part.shard_count = n, part.options = options, part.results_file = "results.csv";
    part.images = matchImages(*run().dataset, run().results, options, false, k, n, &part.total_images);
    files.push_back(dir / ("part" + std::to_string(k) + "of" + std::to_string(n) + ".json"));
    writeMatchPart(files.back(), part);
  }
  return files;
}

TEST(EvalShards, MergedShardsGiveTheUnsplitReportExactly) {
  EvalRun& r = run();
  const EvaluationReport whole = evaluate(*r.dataset, r.results, {});
  ASSERT_EQ(whole.images, 6);
  EXPECT_GT(whole.meanF1(), 0.2);
  EXPECT_LT(whole.meanF1(), 1.0);  // some misses and false detections: a report worth comparing
  for (int n : {1, 2, 3}) {
    test::TempDir dir;
    const MatchPart merged = mergeMatchParts(writeParts(dir.path(), n));
    EXPECT_EQ(merged.shard_count, 1);
    EXPECT_EQ(static_cast<int>(merged.images.size()), merged.total_images);
    expectSameReport(aggregate(merged.images, r.dataset->modelsInfo()), whole, std::to_string(n) + " shards");
  }
}

TEST(EvalShards, TheMergeRefusesMissingRepeatedForeignAndShortParts) {
  test::TempDir dir;
  const std::vector<fs::path> parts = writeParts(dir.path(), 3);
  EXPECT_DATA_ERROR(mergeMatchParts({parts[0], parts[2]}), ErrorKind::kMissingFile, "shard 2 of 3 is missing");
  EXPECT_DATA_ERROR(mergeMatchParts({parts[0], parts[1], parts[1], parts[2]}), ErrorKind::kInvalidValue, "given twice");
  MatchOptions strict;
  strict.k_m = 0.05;
  test::TempDir other;
  const std::vector<fs::path> foreign = writeParts(other.path(), 3, strict);
  EXPECT_DATA_ERROR(mergeMatchParts({parts[0], foreign[1], parts[2]}), ErrorKind::kInvalidValue, "another evaluation");
  MatchPart cut = readMatchPart(parts[1]);
  cut.images.pop_back();
  writeMatchPart(dir / "cut.json", cut);
  EXPECT_DATA_ERROR(mergeMatchParts({parts[0], dir / "cut.json", parts[2]}), ErrorKind::kInvalidValue, "cut short");
  test::writeText(dir / "other.json", "{\"format\": \"something\"}");
  EXPECT_DATA_ERROR(mergeMatchParts({dir / "other.json"}), ErrorKind::kInvalidValue, "not the matches");
}

TEST(EvalShards, FromTheCommandLine) {
  EvalRun& r = run();
  test::TempDir dir;
  std::string out, whole;
  const std::string base = "eval --dataset " + (r.dir / "set").string() + " ";
  ASSERT_EQ(test::runLchf(base + "--results " + (r.dir / "results.csv").string(), dir / "whole.log", &whole), 0) << whole;
  for (int k : {1, 2}) {
    ASSERT_EQ(test::runLchf(base + "--results " + (r.dir / "results.csv").string() + " --shard " + std::to_string(k) +
                                "/2 --matches-out " + (dir / ("m" + std::to_string(k) + ".json")).string(),
                            dir / "shard.log", &out), 0) << out;
  }
  ASSERT_EQ(test::runLchf(base + "--merge " + (dir / "m1.json").string() + " " + (dir / "m2.json").string() + " --out " +
                              (dir / "report").string(), dir / "merge.log", &out), 0) << out;
  const std::string f1 = whole.substr(whole.find("mean F1"));
  EXPECT_NE(out.find(f1), std::string::npos) << out << "\nunsplit:\n" << whole;
  EXPECT_TRUE(fs::exists(dir / "report" / "report.md"));
  EXPECT_EQ(test::runLchf(base + "--merge " + (dir / "m2.json").string(), dir / "bad.log", &out), 2);
  EXPECT_NE(out.find("shard 1 of 2 is missing"), std::string::npos) << out;
}

}  // namespace
}  // namespace lchf::eval
