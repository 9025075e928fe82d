// `lchf eval`: scores BOP results CSVs against a dataset's ground truth.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "dataset/frame_job.h"
#include "eval/evaluate.h"
#include "eval/match_parts.h"
#include "eval/report_writer.h"

namespace lchf::cli {
namespace {

struct EvalOptions {
  std::string dataset, out;
  std::vector<std::string> names;
  std::vector<std::string> results;
  eval::MatchOptions match;
  bool all_gt_images = false;
  std::string shard, matches_out;  // a shard of a split evaluation
  std::vector<std::string> merge;  // the shards' matches, put together
};

// --shard K/N --matches-out FILE: this shard's share of the images matched, written for --merge.
int runShard(const EvalOptions& o, const Dataset& dataset) {
  FrameSelection shard;  // the frame jobs' --shard parser: K/N, or slurm from the job array
  if (const std::string e = parseShard(o.shard, &shard); !e.empty()) {
    std::fprintf(stderr, "error: %s\n", e.c_str());
    return 2;
  }
  if (o.results.size() != 1 || o.matches_out.empty()) {
    std::fprintf(stderr, "error: a shard of an evaluation takes one --results file and --matches-out\n");
    return 2;
  }
  eval::MatchPart part;
  part.shard_index = shard.shard_index, part.shard_count = shard.shard_count;
  part.results_file = std::filesystem::path(o.results.front()).filename().string();
  part.options = o.match;
  part.all_gt_images = o.all_gt_images;
  part.images = eval::matchImages(dataset, readResultsCsv(o.results.front()), o.match, o.all_gt_images, shard.shard_index,
                                  shard.shard_count, &part.total_images);
  eval::writeMatchPart(o.matches_out, part);
  std::printf("shard %d of %d: %zu of %d images judged; wrote %s (lchf eval --merge puts the shards together)\n",
              part.shard_index, part.shard_count, part.images.size(), part.total_images, o.matches_out.c_str());
  return 0;
}

void printReport(const std::string& name, const eval::EvaluationReport& report, const eval::MatchOptions& match) {
  const bool vsd = match.metric == eval::PoseMetric::kVsd;
  const std::string criterion = vsd ? "VSD < " + std::to_string(match.vsd.threshold).substr(0, 4) : "k_m " + std::to_string(match.k_m).substr(0, 4);
  std::printf("%s: %d images, %s, median %.3f s per image (p90 %.3f)\n", name.c_str(), report.images, criterion.c_str(),
              report.median_time_s, report.p90_time_s);
  std::printf("  %-6s %9s %9s %6s %10s %8s %12s\n", "obj", "precision", "recall", "F1", "threshold", "top-1 %",
              vsd ? "mean VSD" : "mean err mm");
  for (const auto& [obj_id, r] : report.objects) {
    std::printf("  %-6d %9.3f %9.3f %6.3f %10.4f %8.1f %12.*f%s\n", obj_id, r.pr.precision_at_best, r.pr.recall_at_best,
                r.pr.best_f1, r.pr.best_threshold, 100.0 * r.top1Rate(), vsd ? 3 : 1, r.mean_tp_error_mm,
                r.symmetric && !vsd ? "  (ADI)" : "");
  }
  std::printf("  mean F1 %.3f\n", report.meanF1());
}

int runEval(EvalOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  if (!o.shard.empty()) return runShard(o, *dataset);
  if (!o.matches_out.empty()) {
    std::fprintf(stderr, "error: --matches-out writes a shard's matches: give --shard K/N\n");
    return 2;
  }
  if (!o.merge.empty()) {
    if (!o.results.empty()) {
      std::fprintf(stderr, "error: --merge evaluates the shards' matches; --results is for an unsplit run\n");
      return 2;
    }
    std::vector<std::filesystem::path> files(o.merge.begin(), o.merge.end());
    const eval::MatchPart whole = eval::mergeMatchParts(files);
    o.match = whole.options;  // the shards' criteria, which the merge checked are the same
    const eval::EvaluationReport report = eval::aggregate(whole.images, dataset->modelsInfo());
    const std::string name = o.names.empty() ? std::filesystem::path(whole.results_file).stem().string() : o.names.front();
    printReport(whole.results_file + " (" + std::to_string(files.size()) + " shards merged)", report, o.match);
    if (!o.out.empty()) {
      eval::writeComparisonReport(o.out, {{name, report}}, o.match, std::filesystem::path(o.dataset).filename().string());
      std::printf("report (Markdown, CSV, JSON, PR curves, F1 bars) written to %s\n", o.out.c_str());
    }
    return 0;
  }
  if (o.results.empty()) {
    std::fprintf(stderr, "error: --results (or --merge of a split evaluation's shards) is required\n");
    return 2;
  }
  if (!o.names.empty() && o.names.size() != o.results.size()) {
    std::fprintf(stderr, "error: --names needs one name per results file (%zu names, %zu files)\n", o.names.size(), o.results.size());
    return 2;
  }
  std::vector<eval::NamedReport> reports;
  for (size_t i = 0; i < o.results.size(); ++i) {
    const std::string& file = o.results[i];
    const auto rows = readResultsCsv(file);
    const eval::EvaluationReport report = eval::evaluate(*dataset, rows, o.match, o.all_gt_images);
    reports.push_back({o.names.empty() ? std::filesystem::path(file).stem().string() : o.names[i], report});
    printReport(file, report, o.match);
  }
  if (!o.out.empty()) {
    eval::writeComparisonReport(o.out, reports, o.match, std::filesystem::path(o.dataset).filename().string());
    std::printf("report (Markdown, CSV, JSON, PR curves, F1 bars) written to %s\n", o.out.c_str());
  }
  return 0;
}

}  // namespace

std::function<int()> addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Score BOP results CSVs against ground truth (ADD/ADI or VSD, precision-recall, F1)");
  cmd->add_option("--dataset", o->dataset, "BOP dataset with ground truth")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--results", o->results, "results CSV file(s)")->check(CLI::ExistingFile);
  cmd->add_option("--k-m", o->match.k_m, "correct if error <= k_m x diameter")->capture_default_str();
  cmd->add_option("--min-visib", o->match.min_visib_fract, "ground truth less visible than this is don't-care")->capture_default_str();
  cmd->add_option("--metric", o->match.metric, "pose error: add (ADD, ADI for symmetric objects) or vsd (Visible Surface Discrepancy; needs depth)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, eval::PoseMetric>{{"add", eval::PoseMetric::kAddAdi}, {"vsd", eval::PoseMetric::kVsd}}))
      ->default_str("add");
  cmd->add_option("--vsd-delta", o->match.vsd.delta_mm, "VSD visibility tolerance, mm")->capture_default_str();
  cmd->add_option("--vsd-tau", o->match.vsd.tau_mm, "VSD misalignment tolerance, mm")->capture_default_str();
  cmd->add_option("--vsd-threshold", o->match.vsd.threshold, "VSD below this is correct")->capture_default_str();
  cmd->add_option("--out", o->out, "report folder: report.md/.csv/.json, pr_obj_<id>.png, f1.png");
  cmd->add_option("--names", o->names, "method names for the results files (default: their file names)");
  cmd->add_flag("--all-images", o->all_gt_images, "count every image with ground truth, not only those in the results");
  cmd->add_option("--shard", o->shard,
                  "K/N: judge only every N-th image (from the K-th) and write the matches to --matches-out, for --merge; "
                  "slurm: K and N from the Slurm job array");
  cmd->add_option("--matches-out", o->matches_out, "with --shard: the file this shard's matches are written to (JSON)");
  cmd->add_option("--merge", o->merge,
                  "the --matches-out files of all N shards of a split evaluation: their report, the unsplit run's")
      ->check(CLI::ExistingFile);
  return [cmd, o]() { return cmd->parsed() ? runEval(*o) : -1; };
}

}  // namespace lchf::cli
