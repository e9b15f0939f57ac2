#pragma once
/// @file Grouped bar charts with error bars (e.g. success per method and setting).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uvd::report {

/// One series: a bar in every group.
struct BarSeries {
  std::string label;           ///< Legend entry.
  std::vector<double> values;  ///< One per group.
  std::vector<double> errors;  ///< Half-length of the error bar per group (empty = none).
  cv::Scalar colour;           ///< BGR fill.
};

/// Groups along x, one bar per series in each.
struct BarChart {
  std::string title;                ///< Above the chart.
  std::string y_label;              ///< Left of the y axis.
  std::vector<std::string> groups;  ///< Group names under the x axis.
  std::vector<BarSeries> series;    ///< Drawn left to right within a group.
  double y_max = 1.0;               ///< Top of the y axis (bottom is 0).
  cv::Size size{1600, 800};         ///< Output size in pixels.
};

/// BGR image of `chart`. Throws std::invalid_argument if a series' values (or its non-empty
/// errors) do not have one entry per group.
cv::Mat render_bar_chart(const BarChart& chart);

}  // namespace uvd::report
