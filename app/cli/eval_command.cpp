// `lchf eval`: scores BOP results CSVs against a dataset's ground truth.
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "eval/evaluate.h"
#include "eval/report_writer.h"

namespace lchf::cli {
namespace {

struct EvalOptions {
  std::string dataset, out;
  std::vector<std::string> names;
  std::vector<std::string> results;
  eval::MatchOptions match;
  bool all_gt_images = false;
};

int runEval(const EvalOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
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
    const bool vsd = o.match.metric == eval::PoseMetric::kVsd;
    const std::string criterion = vsd ? "VSD < " + std::to_string(o.match.vsd.threshold).substr(0, 4) : "k_m " + std::to_string(o.match.k_m).substr(0, 4);
    std::printf("%s: %d images, %s, median %.3f s per image (p90 %.3f)\n", file.c_str(), report.images, criterion.c_str(),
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
  cmd->add_option("--results", o->results, "results CSV file(s)")->required()->check(CLI::ExistingFile);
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
  return [cmd, o]() { return cmd->parsed() ? runEval(*o) : -1; };
}

}  // namespace lchf::cli
