#pragma once
// The report's charts as PNG-ready images: precision-recall curves of several methods on one
// chart (the paper's Fig. 12) and grouped F1 bars. Drawn with OpenCV by hand because the core
// has no plotting library (Qt Charts is GUI-side, and the CLI must not load Qt); the charts
// need little: axes, grid, polylines, bars and a legend.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace lchf::eval {

struct CurveSeries {
  std::string name;
  std::vector<cv::Point2d> points;  // (recall, precision) in [0, 1]
};

// Every chart's `size` is without its legend's extra width: the image grows to the right when
// the series' names are too long for the default legend column (names are never cut).
cv::Mat drawPrCurves(const std::string& title, const std::vector<CurveSeries>& series, cv::Size size = {640, 480});

// values[m][g]: method m's value for group g, in [0, 1].
cv::Mat drawGroupedBars(const std::string& title, const std::vector<std::string>& groups,
                        const std::vector<std::string>& methods, const std::vector<std::vector<double>>& values,
                        cv::Size size = {720, 420});

// A value in [0, 1] (F1) against a parameter: one polyline with markers per series, the x axis
// spanning the given ticks (the parameter values studied, labelled as given).
struct LineSeries {
  std::string name;
  std::vector<cv::Point2d> points;  // (parameter, value)
};
cv::Mat drawLineChart(const std::string& title, const std::string& x_label, const std::vector<double>& x_ticks,
                      const std::vector<std::string>& tick_labels, const std::vector<LineSeries>& series,
                      const std::string& y_label = "F1", cv::Size size = {640, 420});

// The colour of series k (BGR), shared by both charts so a method keeps its colour.
cv::Scalar seriesColour(int k);

}  // namespace lchf::eval
