#pragma once
// `lchf eval --out DIR`: the comparison of several methods' results on one dataset as
// report.md (tables), report.csv and report.json (one row per method and object), one
// precision-recall chart per object with every method (pr_obj_<id>.png) and grouped F1 bars
// (f1.png). Runtime ratios are against the first method. Every file is written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "eval/evaluate.h"

namespace lchf::eval {

struct NamedReport {
  std::string method;  // e.g. the results file's stem
  EvaluationReport report;
};

void writeComparisonReport(const std::filesystem::path& dir, const std::vector<NamedReport>& reports,
                           const MatchOptions& options, const std::string& dataset_name);

// The Markdown tables alone (also printed by `lchf eval`).
std::string comparisonMarkdown(const std::vector<NamedReport>& reports, const MatchOptions& options);

}  // namespace lchf::eval
