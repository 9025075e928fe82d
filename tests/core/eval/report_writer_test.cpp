// lchf eval's report: tables, CSV, JSON and charts for several methods.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/plots.h"
#include "eval/report_writer.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::eval {
namespace {

EvaluationReport reportWith(double f1, double time_s, double recall_shift = 0.0) {
  EvaluationReport r;
  ObjectReport o;
  o.obj_id = 1;
  o.pr.best_f1 = f1;
  o.pr.precision_at_best = 0.8;
  o.pr.recall_at_best = 0.5;
  o.pr.curve = {{0.9, 1.0, 0.2 + recall_shift}, {0.5, 0.8, 0.5 + recall_shift}, {0.1, 0.4, 0.7 + recall_shift}};
  o.images = 4;
  o.top1_correct = 3;
  r.objects[1] = o;
  r.images = 4;
  r.median_time_s = time_s;
  r.p90_time_s = 2 * time_s;
  return r;
}

TEST(ReportWriter, WritesTablesDataAndCharts) {
  test::TempDir dir;
  const std::vector<NamedReport> reports = {{"lchf", reportWith(0.6, 0.5)}, {"linemod", reportWith(0.4, 1.0, 0.2)}};
  writeComparisonReport(dir / "report", reports, MatchOptions{}, "bp");
  const std::string md = readFile(dir / "report" / "report.md");
  EXPECT_NE(md.find("| lchf | 1 | 0.800 | 0.500 | 0.600 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| linemod | 0.400 | 4 | 1.000 | 2.000 | 2.00 |"), std::string::npos) << md;  // runtime ratio to lchf
  const std::string csv = readFile(dir / "report" / "report.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const auto json = nlohmann::json::parse(readFile(dir / "report" / "report.json"));
  ASSERT_EQ(json["methods"].size(), 2u);
  EXPECT_EQ(json["methods"][1]["objects"][0]["pr_curve"].size(), 3u);
  EXPECT_DOUBLE_EQ(json["methods"][0]["objects"][0]["top1_rate"].get<double>(), 0.75);
  const cv::Mat pr = cv::imread((dir / "report" / "pr_obj_000001.png").string());
  const cv::Mat bars = cv::imread((dir / "report" / "f1.png").string());
  ASSERT_FALSE(pr.empty());
  ASSERT_FALSE(bars.empty());
  // Each method's colour appears inside both charts' plot areas (left of the legend column).
  for (int k = 0; k < 2; ++k) {
    const cv::Scalar c = seriesColour(k);
    for (const cv::Mat* img : {&pr, &bars}) {
      cv::Mat hits;
      cv::inRange((*img)(cv::Rect(0, 0, img->cols - 170, img->rows)), c - cv::Scalar(2, 2, 2), c + cv::Scalar(2, 2, 2), hits);
      EXPECT_GT(cv::countNonZero(hits), 200) << "method " << k;
    }
  }
}

TEST(Plots, FourteenMethodsGetFourteenColours) {
  // make results compares fourteen methods on one chart.
  for (int a = 0; a < 14; ++a)
    for (int b = a + 1; b < 14; ++b) EXPECT_GT(cv::norm(seriesColour(a) - seriesColour(b)), 30.0) << a << " " << b;
}

TEST(Plots, TheLegendShowsWholeNames) {
  // Names that differ only at their ends (as the results' rows do) are drawn whole: the image
  // grows to the right and ink reaches past the chart's default width.
  const std::vector<std::string> names = {"lchf-in-plane-no-turns-no-iterations", "lchf-in-plane-no-priors-no-iterations"};
  const cv::Mat bars = drawGroupedBars("t", {"a"}, names, {{0.5}, {0.6}});
  ASSERT_GT(bars.cols, 720);
  cv::Mat gray, ink;
  cv::cvtColor(bars, gray, cv::COLOR_BGR2GRAY);
  cv::threshold(gray, ink, 100, 255, cv::THRESH_BINARY_INV);
  EXPECT_GT(cv::countNonZero(ink.colRange(720, bars.cols)), 20);
  const cv::Mat short_names = drawGroupedBars("t", {"a"}, {"m0", "m1"}, {{0.5}, {0.6}});
  EXPECT_EQ(short_names.cols, 720);
}

TEST(Plots, BarHeightsFollowTheValues) {
  const cv::Mat bars = drawGroupedBars("t", {"a"}, {"m0", "m1"}, {{1.0}, {0.25}});
  auto height = [&](int k) {
    cv::Mat hits;
    const cv::Scalar c = seriesColour(k);
    cv::inRange(bars, c, c, hits);
    cv::Mat rows;
    cv::reduce(hits, rows, 1, cv::REDUCE_MAX);
    return cv::countNonZero(rows) - 10;  // minus the legend swatch
  };
  EXPECT_NEAR(height(1) / static_cast<double>(height(0)), 0.25, 0.05);
}

TEST(Plots, LineChartMarkersSitAtTheirValues) {
  // F1 1.0 at x = 1 and 0.5 at x = 3: the markers' heights above the axis are in ratio 2:1.
  const cv::Mat chart = drawLineChart("t", "x", {1, 2, 3}, {"1", "2", "3"}, {{"s", {{1, 1.0}, {3, 0.5}}}});
  cv::Mat hits;
  const cv::Scalar c = seriesColour(0);
  cv::inRange(chart(cv::Rect(0, 0, chart.cols - 170, chart.rows)), c, c, hits);
  std::vector<cv::Point> points;
  cv::findNonZero(hits, points);
  ASSERT_FALSE(points.empty());
  int top = chart.rows, bottom = 0, left = chart.cols, right = 0;
  for (const auto& p : points) top = std::min(top, p.y), bottom = std::max(bottom, p.y), left = std::min(left, p.x), right = std::max(right, p.x);
  const int axis_y = chart.rows - 50;  // the plot area's bottom (kBottom)
  EXPECT_NEAR((axis_y - (bottom - 4)) / static_cast<double>(axis_y - (top + 4)), 0.5, 0.05);
  EXPECT_GT(right - left, 300);  // the line spans the chart
}

}  // namespace
}  // namespace lchf::eval
