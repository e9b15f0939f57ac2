/// @file Grouped bar charts with OpenCV drawing primitives.

#include "daemon/report/bar_chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "daemon/report/plot.h"
#include "daemon/report/text.h"

namespace uvd::report {
namespace {

const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kLeft = 110, kRight = 40, kTop = 90, kBottom = 110;

}  // namespace

cv::Mat render_bar_chart(const BarChart& chart) {
  const std::size_t groups = chart.groups.size();
  for (const BarSeries& s : chart.series) {
    if (s.values.size() != groups || (!s.errors.empty() && s.errors.size() != groups)) {
      throw std::invalid_argument("bar chart: series '" + s.label + "' needs one value per group");
    }
  }
  if (!(chart.y_max > 0)) throw std::invalid_argument("bar chart: y_max must be > 0");
  cv::Mat img(chart.size, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(kLeft, kTop, chart.size.width - kLeft - kRight,
                      chart.size.height - kTop - kBottom);
  const auto py = [&](double v) {
    return area.y + area.height - std::clamp(v / chart.y_max, 0.0, 1.0) * area.height;
  };
  for (double tick : nice_ticks(0.0, chart.y_max, 6)) {
    const int y = static_cast<int>(py(tick));
    cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, 1);
    draw_text(img, fmt::format("{:.2g}", std::abs(tick) < 1e-12 ? 0.0 : tick), {area.x - 10, y + 7},
              20, kInk, Align::kRight);
  }
  cv::line(img, {area.x, area.y + area.height}, {area.x + area.width, area.y + area.height}, kInk,
           2);
  cv::line(img, {area.x, area.y}, {area.x, area.y + area.height}, kInk, 2);
  if (!chart.title.empty()) {
    draw_text(img, chart.title, {chart.size.width / 2, 40}, 28, kInk, Align::kCenter, true);
  }
  if (!chart.y_label.empty()) {
    draw_text(img, chart.y_label, {35, area.y + area.height / 2}, 22, kInk, Align::kCenter, false,
              true);
  }
  const double group_width = groups ? static_cast<double>(area.width) / groups : 0;
  const double bar_width = chart.series.empty() ? 0 : 0.8 * group_width / chart.series.size();
  for (std::size_t g = 0; g < groups; ++g) {
    const double left = area.x + g * group_width + 0.1 * group_width;
    draw_text(img, chart.groups[g],
              {static_cast<int>(area.x + (g + 0.5) * group_width), area.y + area.height + 35}, 22,
              kInk, Align::kCenter);
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const BarSeries& series = chart.series[s];
      const int x0 = static_cast<int>(left + s * bar_width);
      const int x1 = static_cast<int>(left + (s + 1) * bar_width) - 3;
      const double v = series.values[g];
      cv::rectangle(img, cv::Point(x0, static_cast<int>(py(v))),
                    cv::Point(x1, area.y + area.height), series.colour, cv::FILLED);
      if (!series.errors.empty() && series.errors[g] > 0) {
        const int xm = (x0 + x1) / 2;
        const int lo = static_cast<int>(py(v - series.errors[g]));
        const int hi = static_cast<int>(py(v + series.errors[g]));
        cv::line(img, {xm, lo}, {xm, hi}, kInk, 2);
        cv::line(img, {xm - 6, lo}, {xm + 6, lo}, kInk, 2);
        cv::line(img, {xm - 6, hi}, {xm + 6, hi}, kInk, 2);
      }
      draw_text(img, fmt::format("{:.2f}", v), {(x0 + x1) / 2, static_cast<int>(py(v)) - 8}, 16,
                kInk, Align::kCenter);
    }
  }
  // Legend along the bottom.
  int x = area.x;
  for (const BarSeries& s : chart.series) {
    const int y = chart.size.height - 35;
    cv::rectangle(img, cv::Point(x, y - 16), cv::Point(x + 22, y + 4), s.colour, cv::FILLED);
    draw_text(img, s.label, {x + 30, y + 2}, 20, kInk);
    x += 60 + text_size(s.label, 20).width;
  }
  return img;
}

}  // namespace uvd::report
