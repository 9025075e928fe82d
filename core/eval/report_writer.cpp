#include "eval/report_writer.h"

#include <cstdio>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dataset/images.h"
#include "eval/plots.h"
#include "util/atomic_file.h"

namespace lchf::eval {
namespace {

std::string fixed(double v, int decimals) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}

std::set<int> allObjects(const std::vector<NamedReport>& reports) {
  std::set<int> ids;
  for (const auto& r : reports)
    for (const auto& [id, o] : r.report.objects) ids.insert(id);
  return ids;
}

const ObjectReport* find(const NamedReport& r, int obj_id) {
  const auto it = r.report.objects.find(obj_id);
  return it == r.report.objects.end() ? nullptr : &it->second;
}

}  // namespace

std::string comparisonMarkdown(const std::vector<NamedReport>& reports, const MatchOptions& options) {
  std::ostringstream md;
  const bool vsd = options.metric == PoseMetric::kVsd;
  if (vsd) {
    md << "Correct when the Visible Surface Discrepancy (delta " << fixed(options.vsd.delta_mm, 0) << " mm, tau "
       << fixed(options.vsd.tau_mm, 0) << " mm) is below " << fixed(options.vsd.threshold, 2);
  } else {
    md << "Correct when the pose error (ADD, ADI for symmetric objects) is at most " << fixed(options.k_m, 2) << " x the diameter";
  }
  md << "; ground truth less than " << fixed(100 * options.min_visib_fract, 0)
     << "% visible is don't-care. F1 at each method's best score threshold.\n\n";
  md << "| method | object | precision | recall | F1 | threshold | top-1 % | " << (vsd ? "mean VSD" : "mean error mm") << " |\n";
  md << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : reports) {
    for (const auto& [id, o] : r.report.objects) {
      md << "| " << r.method << " | " << id << (o.symmetric ? " (ADI)" : "") << " | " << fixed(o.pr.precision_at_best, 3) << " | "
         << fixed(o.pr.recall_at_best, 3) << " | " << fixed(o.pr.best_f1, 3) << " | " << fixed(o.pr.best_threshold, 4) << " | "
         << fixed(100 * o.top1Rate(), 1) << " | " << fixed(o.mean_tp_error_mm, vsd ? 3 : 1) << " |\n";
    }
  }
  md << "\n| method | mean F1 | images | median s / image | p90 s / image | runtime / " << (reports.empty() ? "" : reports[0].method)
     << " |\n| --- | ---: | ---: | ---: | ---: | ---: |\n";
  const double base = reports.empty() ? 0.0 : reports[0].report.median_time_s;
  for (const auto& r : reports) {
    md << "| " << r.method << " | " << fixed(r.report.meanF1(), 3) << " | " << r.report.images << " | "
       << fixed(r.report.median_time_s, 3) << " | " << fixed(r.report.p90_time_s, 3) << " | "
       << (base > 0 ? fixed(r.report.median_time_s / base, 2) : std::string("-")) << " |\n";
  }
  return md.str();
}

void writeComparisonReport(const std::filesystem::path& dir, const std::vector<NamedReport>& reports,
                           const MatchOptions& options, const std::string& dataset_name) {
  writeFileAtomically(dir / "report.md", "# Evaluation on " + dataset_name + "\n\n" + comparisonMarkdown(reports, options));

  std::ostringstream csv;
  csv << "method,obj_id,symmetric,precision,recall,f1,threshold,top1_rate,mean_error_mm,images,median_time_s,p90_time_s\n";
  nlohmann::json json = {{"dataset", dataset_name}, {"k_m", options.k_m}, {"min_visib_fract", options.min_visib_fract},
                         {"metric", options.metric == PoseMetric::kVsd ? "vsd" : "add/adi"}};
  if (options.metric == PoseMetric::kVsd)
    json["vsd"] = {{"delta_mm", options.vsd.delta_mm}, {"tau_mm", options.vsd.tau_mm}, {"threshold", options.vsd.threshold}};
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& r : reports) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& [id, o] : r.report.objects) {
      csv << r.method << ',' << id << ',' << (o.symmetric ? 1 : 0) << ',' << o.pr.precision_at_best << ',' << o.pr.recall_at_best << ','
          << o.pr.best_f1 << ',' << o.pr.best_threshold << ',' << o.top1Rate() << ',' << o.mean_tp_error_mm << ',' << o.images << ','
          << r.report.median_time_s << ',' << r.report.p90_time_s << '\n';
      nlohmann::json curve = nlohmann::json::array();
      for (const auto& p : o.pr.curve) curve.push_back({{"threshold", p.threshold}, {"precision", p.precision}, {"recall", p.recall}});
      objects.push_back({{"obj_id", id}, {"symmetric", o.symmetric}, {"precision", o.pr.precision_at_best},
                         {"recall", o.pr.recall_at_best}, {"f1", o.pr.best_f1}, {"threshold", o.pr.best_threshold},
                         {"top1_rate", o.top1Rate()}, {"mean_error_mm", o.mean_tp_error_mm}, {"images", o.images}, {"pr_curve", curve}});
    }
    methods.push_back({{"method", r.method}, {"mean_f1", r.report.meanF1()}, {"images", r.report.images},
                       {"median_time_s", r.report.median_time_s}, {"p90_time_s", r.report.p90_time_s}, {"objects", objects}});
  }
  json["methods"] = methods;
  writeFileAtomically(dir / "report.csv", csv.str());
  writeFileAtomically(dir / "report.json", json.dump(2) + "\n");

  std::vector<std::string> groups, names;
  for (const auto& r : reports) names.push_back(r.method);
  std::vector<std::vector<double>> f1(reports.size());
  for (int id : allObjects(reports)) {
    groups.push_back("obj " + std::to_string(id));
    std::vector<CurveSeries> series;
    for (size_t m = 0; m < reports.size(); ++m) {
      const ObjectReport* o = find(reports[m], id);
      CurveSeries s{reports[m].method, {}};
      if (o) {
        for (const auto& p : o->pr.curve) s.points.emplace_back(p.recall, p.precision);
      }
      series.push_back(s);
      f1[m].push_back(o ? o->pr.best_f1 : 0.0);
    }
    char name[32];
    std::snprintf(name, sizeof name, "pr_obj_%06d.png", id);
    writeColourImage(dir / name, drawPrCurves("Precision-recall, object " + std::to_string(id), series));
  }
  writeColourImage(dir / "f1.png", drawGroupedBars("F1 per object", groups, names, f1));
}

}  // namespace lchf::eval
