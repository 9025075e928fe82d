#include "eval/plots.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace lchf::eval {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225);
constexpr int kLeft = 60, kRight = 170, kTop = 40, kBottom = 50;
constexpr double kLegendScale = 0.42;

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45, cv::Scalar colour = kInk) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The unit square [0, 1]^2 mapped into the plot area.
struct Frame {
  cv::Rect area;
  cv::Point at(double x, double y) const {
    return {area.x + cvRound(x * area.width), area.y + area.height - cvRound(y * area.height)};
  }
};

// The legend's width: at least kRight, wider for long names (whole names: the results' rows
// differ at their ends, "lchf-in-plane-no-turns-..." and "lchf-in-plane-no-priors-...").
int legendWidth(const std::vector<std::string>& names) {
  int widest = 0, baseline = 0;
  for (const std::string& n : names)
    widest = std::max(widest, cv::getTextSize(n, cv::FONT_HERSHEY_SIMPLEX, kLegendScale, 1, &baseline).width);
  return std::max(kRight, 14 + 24 + widest + 10);
}

// A white chart of `size` plus however much wider the legend needs, and that legend width.
cv::Mat canvas(cv::Size size, const std::vector<std::string>& names, int* legend_width) {
  *legend_width = legendWidth(names);
  return cv::Mat(size.height, size.width + *legend_width - kRight, CV_8UC3, cv::Scalar(255, 255, 255));
}

Frame axes(cv::Mat& img, int legend_width, const std::string& title, const std::string& x_label, const std::string& y_label,
           bool x_ticks) {
  Frame f{cv::Rect(kLeft, kTop, img.cols - kLeft - legend_width, img.rows - kTop - kBottom)};
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    cv::line(img, f.at(0, v), f.at(1, v), kGrid, 1);
    if (x_ticks) cv::line(img, f.at(v, 0), f.at(v, 1), kGrid, 1);
    char label[8];
    std::snprintf(label, sizeof label, "%.1f", v);
    if (i % 2 == 0) {
      text(img, label, f.at(0, v) + cv::Point(-32, 5), 0.4);
      if (x_ticks) text(img, label, f.at(v, 0) + cv::Point(-10, 18), 0.4);
    }
  }
  cv::rectangle(img, f.area, kInk, 1);
  text(img, title, {kLeft, 24}, 0.55);
  if (!x_label.empty()) text(img, x_label, {f.area.x + f.area.width / 2 - 20, img.rows - 12});
  text(img, y_label, {6, kTop - 8});
  return f;
}

void legend(cv::Mat& img, int legend_width, const std::vector<std::string>& names) {
  for (size_t k = 0; k < names.size(); ++k) {
    const cv::Point at(img.cols - legend_width + 14, kTop + 12 + 22 * static_cast<int>(k));
    cv::rectangle(img, at + cv::Point(0, -9), at + cv::Point(18, 1), seriesColour(static_cast<int>(k)), cv::FILLED);
    text(img, names[k], at + cv::Point(24, 0), kLegendScale);
  }
}

}  // namespace

cv::Scalar seriesColour(int k) {
  // Tableau 10 (BGR), two darker ones, a light green and a light pink: fourteen methods on one
  // chart before a colour repeats.
  static const cv::Scalar colours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},  {189, 103, 148},
                                       {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23},
                                       {30, 30, 30},   {0, 90, 150},   {140, 220, 140}, {170, 170, 250}};
  return colours[k % 14];
}

cv::Mat drawPrCurves(const std::string& title, const std::vector<CurveSeries>& series, cv::Size size) {
  std::vector<std::string> names;
  for (const CurveSeries& s : series) names.push_back(s.name);
  int legend_width = 0;
  cv::Mat img = canvas(size, names, &legend_width);
  const Frame f = axes(img, legend_width, title, "recall", "precision", true);
  for (size_t k = 0; k < series.size(); ++k) {
    std::vector<cv::Point> poly;
    for (const cv::Point2d& p : series[k].points) poly.push_back(f.at(std::clamp(p.x, 0.0, 1.0), std::clamp(p.y, 0.0, 1.0)));
    if (poly.size() == 1) cv::circle(img, poly[0], 3, seriesColour(static_cast<int>(k)), cv::FILLED);
    if (poly.size() > 1) cv::polylines(img, poly, false, seriesColour(static_cast<int>(k)), 2, cv::LINE_AA);
  }
  legend(img, legend_width, names);
  return img;
}

cv::Mat drawGroupedBars(const std::string& title, const std::vector<std::string>& groups, const std::vector<std::string>& methods,
                        const std::vector<std::vector<double>>& values, cv::Size size) {
  int legend_width = 0;
  cv::Mat img = canvas(size, methods, &legend_width);
  const Frame f = axes(img, legend_width, title, "", "F1", false);
  const double group_width = 1.0 / std::max<size_t>(1, groups.size());
  const double bar = group_width * 0.8 / std::max<size_t>(1, methods.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    const double x0 = g * group_width + group_width * 0.1;
    for (size_t m = 0; m < methods.size(); ++m) {
      const double v = m < values.size() && g < values[m].size() ? std::clamp(values[m][g], 0.0, 1.0) : 0.0;
      cv::rectangle(img, f.at(x0 + m * bar, 0), f.at(x0 + (m + 1) * bar, v) + cv::Point(-1, 0), seriesColour(static_cast<int>(m)), cv::FILLED);
    }
    text(img, groups[g], f.at(x0, 0) + cv::Point(0, 18), 0.42);
  }
  legend(img, legend_width, methods);
  return img;
}

cv::Mat drawLineChart(const std::string& title, const std::string& x_label, const std::vector<double>& x_ticks,
                      const std::vector<std::string>& tick_labels, const std::vector<LineSeries>& series,
                      const std::string& y_label, cv::Size size) {
  std::vector<std::string> names;
  for (const LineSeries& s : series) names.push_back(s.name);
  int legend_width = 0;
  cv::Mat img = canvas(size, names, &legend_width);
  const Frame f = axes(img, legend_width, title, x_label, y_label, false);
  double lo = 0.0, hi = 1.0;
  if (!x_ticks.empty()) {
    lo = *std::min_element(x_ticks.begin(), x_ticks.end());
    hi = *std::max_element(x_ticks.begin(), x_ticks.end());
  }
  // A margin on both sides so the first and last markers are not on the frame.
  const double span = hi > lo ? hi - lo : 1.0;
  auto x_of = [&](double x) { return 0.04 + 0.92 * (x - lo) / span; };
  for (size_t i = 0; i < x_ticks.size(); ++i) {
    const double x = x_of(x_ticks[i]);
    cv::line(img, f.at(x, 0), f.at(x, 1), kGrid, 1);
    const std::string label = i < tick_labels.size() ? tick_labels[i] : std::to_string(x_ticks[i]);
    text(img, label, f.at(x, 0) + cv::Point(-4 * static_cast<int>(label.size()), 18), 0.4);
  }
  cv::rectangle(img, f.area, kInk, 1);
  for (size_t k = 0; k < series.size(); ++k) {
    std::vector<cv::Point> poly;
    for (const cv::Point2d& p : series[k].points) poly.push_back(f.at(x_of(p.x), std::clamp(p.y, 0.0, 1.0)));
    const cv::Scalar colour = seriesColour(static_cast<int>(k));
    if (poly.size() > 1) cv::polylines(img, poly, false, colour, 2, cv::LINE_AA);
    for (const cv::Point& p : poly) cv::circle(img, p, 4, colour, cv::FILLED, cv::LINE_AA);
  }
  legend(img, legend_width, names);
  return img;
}

}  // namespace lchf::eval
