#pragma once
/// @file A small publication-style line plot drawn with OpenCV: axes with nice ticks, grid,
/// labels, legend, markers and vertical reference lines.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace uvd::report {

/// Colour `i` of a colour-blind-safe palette (Okabe-Ito), BGR; cycles.
cv::Scalar palette(int i);

/// A polyline.
struct LineSeries {
  std::vector<double> x;  ///< Abscissae (same length as y).
  std::vector<double> y;  ///< Ordinates; non-finite values break the line.
  cv::Scalar colour;      ///< BGR.
  std::string label;      ///< Legend entry ("" = not in the legend).
  double width = 2.5;     ///< Line width in pixels.
  bool dashed = false;    ///< Dashed instead of solid.
};

/// A filled circle, e.g. a chosen maximum.
struct PointMarker {
  double x = 0;       ///< Abscissa.
  double y = 0;       ///< Ordinate.
  cv::Scalar colour;  ///< BGR fill.
  std::string label;  ///< Small text next to the marker ("" = none).
};

/// A vertical line across the plot area, e.g. a subgoal.
struct VerticalLine {
  double x = 0;                   ///< Abscissa.
  cv::Scalar colour{40, 40, 40};  ///< BGR.
  std::string label;              ///< Text at the top of the line ("" = none).
  bool dotted = true;             ///< Dotted instead of solid.
};

/// Everything a line plot shows.
struct LinePlot {
  std::string title;                                 ///< Above the plot ("" = none).
  std::string x_label;                               ///< Under the x axis.
  std::string y_label;                               ///< Left of the y axis, vertical.
  std::vector<LineSeries> series;                    ///< Drawn in order.
  std::vector<PointMarker> markers;                  ///< Drawn over the lines.
  std::vector<VerticalLine> vertical_lines;          ///< Drawn under the lines.
  std::optional<std::pair<double, double>> x_range;  ///< Default: data range.
  std::optional<std::pair<double, double>> y_range;  ///< Default: data range, padded.
  cv::Size size{1800, 900};                          ///< Output size in pixels.
  int legend_columns = 1;                            ///< Legend layout.
};

/// Renders the plot as a CV_8UC3 BGR image on white.
cv::Mat render_line_plot(const LinePlot& plot);

/// "Nice" tick positions (1, 2, 2.5, 5 x 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);

/// Writes a BGR image as PNG; throws std::runtime_error naming the path on failure.
void write_png(const std::string& path, const cv::Mat& bgr);

/// Stacks images vertically on white, centred (different widths allowed).
cv::Mat stack_vertically(const std::vector<cv::Mat>& images);

}  // namespace uvd::report
