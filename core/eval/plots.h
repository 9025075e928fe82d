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

cv::Mat drawPrCurves(const std::string& title, const std::vector<CurveSeries>& series, cv::Size size = {640, 480});

// values[m][g]: method m's value for group g, in [0, 1].
cv::Mat drawGroupedBars(const std::string& title, const std::vector<std::string>& groups,
                        const std::vector<std::string>& methods, const std::vector<std::vector<double>>& values,
                        cv::Size size = {720, 420});

// The colour of series k (BGR), shared by both charts so a method keeps its colour.
cv::Scalar seriesColour(int k);

}  // namespace lchf::eval
