/// @file Line plots with OpenCV drawing primitives.

#include "daemon/report/plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "daemon/report/text.h"

namespace uvd::report {
namespace {

const cv::Scalar kInk(30, 30, 30);
const cv::Scalar kGrid(232, 232, 232);

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  return fmt::format("{:.{}f}", std::abs(value) < step * 1e-6 ? 0.0 : value, decimals);
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& colour, int width,
                 double dash, double gap) {
  const cv::Point2d d = b - a;
  const double length = std::hypot(d.x, d.y);
  if (length <= 0) return;
  const cv::Point2d u = d / length;
  for (double s = 0; s < length; s += dash + gap) {
    const double e = std::min(length, s + dash);
    cv::line(img, a + u * s, a + u * e, colour, width, cv::LINE_AA);
  }
}

/// The data ranges a plot shows.
struct Ranges {
  double x_lo, x_hi, y_lo, y_hi;
};

/// Tick positions on both axes.
struct Ticks {
  std::vector<double> x, y;
  double x_step, y_step;  // spacing, which sets the label decimals
};

/// The plot area inside the image and the data-to-pixel mapping.
struct Frame {
  cv::Rect area;
  Ranges range;

  double px(double x) const {
    return area.x + (x - range.x_lo) / (range.x_hi - range.x_lo) * area.width;
  }
  double py(double y) const {
    return area.y + area.height - (y - range.y_lo) / (range.y_hi - range.y_lo) * area.height;
  }
  /// Relative to the plot area (for drawing on the clipped canvas).
  cv::Point2d local(double x, double y) const {
    return cv::Point2d(px(x) - area.x, py(y) - area.y);
  }
};

/// The finite data's bounding box unless the plot sets a range; y padded by 6% when automatic.
Ranges data_ranges(const LinePlot& plot) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, s.y[i]);
      y_hi = std::max(y_hi, s.y[i]);
    }
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  if (plot.x_range) std::tie(x_lo, x_hi) = *plot.x_range;
  if (plot.y_range) {
    std::tie(y_lo, y_hi) = *plot.y_range;
  } else {
    const double pad = (y_hi - y_lo) * 0.06 + 1e-12;
    y_lo -= pad;
    y_hi += pad;
  }
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  if (y_hi <= y_lo) y_hi = y_lo + 1;
  return {x_lo, x_hi, y_lo, y_hi};
}

Ticks ticks_for(const Ranges& r) {
  Ticks t{nice_ticks(r.x_lo, r.x_hi, 10), nice_ticks(r.y_lo, r.y_hi, 6), 1.0, 1.0};
  if (t.x.size() > 1) t.x_step = t.x[1] - t.x[0];
  if (t.y.size() > 1) t.y_step = t.y[1] - t.y[0];
  return t;
}

/// The plot area: the image less margins sized for the tick labels, axis labels and title.
cv::Rect plot_area(const LinePlot& plot, const Ticks& ticks, int font) {
  int y_tick_width = 0;
  for (double t : ticks.y)
    y_tick_width = std::max(y_tick_width, text_size(tick_label(t, ticks.y_step), font).width);
  const int left = font * 2 + y_tick_width + font;
  const int right = font * 2;
  const int top = plot.title.empty() ? font * 2 : font * 4;
  const int bottom = font * 5;
  return cv::Rect(left, top, plot.size.width - left - right, plot.size.height - top - bottom);
}

void draw_grid_and_ticks(cv::Mat& img, const Frame& frame, const Ticks& ticks, int font) {
  const cv::Rect& area = frame.area;
  const int tick = font / 2;
  for (double t : ticks.x) {
    const int x = static_cast<int>(std::lround(frame.px(t)));
    if (x < area.x - 1 || x > area.br().x + 1) continue;
    cv::line(img, {x, area.y}, {x, area.br().y}, kGrid, 1, cv::LINE_AA);
    cv::line(img, {x, area.br().y}, {x, area.br().y + tick}, kInk, 2, cv::LINE_AA);
    draw_text(img, tick_label(t, ticks.x_step), {x, area.br().y + tick + font + 2}, font, kInk,
              Align::kCenter);
  }
  for (double t : ticks.y) {
    const int y = static_cast<int>(std::lround(frame.py(t)));
    if (y < area.y - 1 || y > area.br().y + 1) continue;
    cv::line(img, {area.x, y}, {area.br().x, y}, kGrid, 1, cv::LINE_AA);
    cv::line(img, {area.x - tick, y}, {area.x, y}, kInk, 2, cv::LINE_AA);
    draw_text(img, tick_label(t, ticks.y_step), {area.x - tick - 6, y + font * 2 / 5}, font, kInk,
              Align::kRight);
  }
}

// The draw_*_in_area functions draw on the plot area's canvas, which clips to it.

void draw_vertical_lines_in_area(cv::Mat& canvas, const std::vector<VerticalLine>& lines,
                                 const Frame& frame) {
  for (const auto& v : lines) {
    const cv::Point2d a = frame.local(v.x, frame.range.y_hi);
    const cv::Point2d b = frame.local(v.x, frame.range.y_lo);
    if (v.dotted) {
      dashed_line(canvas, a, b, v.colour, 2, 4, 6);
    } else {
      cv::line(canvas, a, b, v.colour, 2, cv::LINE_AA);
    }
  }
}

void draw_series_in_area(cv::Mat& canvas, const std::vector<LineSeries>& series,
                         const Frame& frame) {
  for (const auto& s : series) {
    const int width = std::max(1, static_cast<int>(std::lround(s.width)));
    for (std::size_t i = 1; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i - 1]) || !std::isfinite(s.y[i])) continue;
      const cv::Point2d a = frame.local(s.x[i - 1], s.y[i - 1]);
      const cv::Point2d b = frame.local(s.x[i], s.y[i]);
      if (s.dashed) {
        dashed_line(canvas, a, b, s.colour, width, 10, 6);
      } else {
        cv::line(canvas, a, b, s.colour, width, cv::LINE_AA);
      }
    }
  }
}

void draw_markers_in_area(cv::Mat& canvas, const std::vector<PointMarker>& markers,
                          const Frame& frame, int font) {
  for (const auto& m : markers) {
    const cv::Point2d p = frame.local(m.x, m.y);
    cv::circle(canvas, p, font / 2 + 2, cv::Scalar::all(255), cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, p, font / 2, m.colour, cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, p, font / 2, kInk, 1, cv::LINE_AA);
    if (!m.label.empty())
      draw_text(canvas, m.label,
                cv::Point(static_cast<int>(p.x) + font / 2 + 4, static_cast<int>(p.y) - font / 2),
                font * 4 / 5, kInk);
  }
}

/// Vertical line labels along the top edge of the plot area.
void draw_vertical_line_labels(cv::Mat& img, const std::vector<VerticalLine>& lines,
                               const Frame& frame, int font) {
  for (const auto& v : lines) {
    if (v.label.empty()) continue;
    const int x = static_cast<int>(std::lround(frame.px(v.x)));
    draw_text(img, v.label, {x, frame.area.y - font / 3}, font * 4 / 5, v.colour, Align::kCenter);
  }
}

void draw_axis_labels_and_title(cv::Mat& img, const LinePlot& plot, const cv::Rect& area,
                                int font) {
  if (!plot.x_label.empty())
    draw_text(img, plot.x_label, {area.x + area.width / 2, plot.size.height - font}, font * 11 / 10,
              kInk, Align::kCenter);
  if (!plot.y_label.empty())
    draw_text(img, plot.y_label, {font, area.y + area.height / 2}, font * 11 / 10, kInk,
              Align::kCenter, false, true);
  if (!plot.title.empty())
    draw_text(img, plot.title, {area.x + area.width / 2, font * 2 + font / 2}, font * 13 / 10, kInk,
              Align::kCenter, true);
}

/// The legend of the labelled series, top right inside the plot area, on translucent white.
void draw_legend(cv::Mat& img, const LinePlot& plot, const cv::Rect& area, int font) {
  std::vector<const LineSeries*> entries;
  for (const auto& s : plot.series)
    if (!s.label.empty()) entries.push_back(&s);
  if (entries.empty()) return;
  const int columns = std::max(1, plot.legend_columns);
  const int rows = (static_cast<int>(entries.size()) + columns - 1) / columns;
  const int swatch = font * 2;
  int entry_width = 0;
  for (const auto* e : entries)
    entry_width = std::max(entry_width, text_size(e->label, font).width);
  entry_width += swatch + font;
  const int line_height = font * 3 / 2;
  const cv::Size box(columns * entry_width + font, rows * line_height + font * 3 / 4);
  const cv::Point origin(area.br().x - box.width - font / 2, area.y + font / 2);
  cv::Mat region = img(cv::Rect(origin, box) & cv::Rect({0, 0}, img.size()));
  region = region * 0.15 + cv::Scalar::all(255 * 0.85);  // translucent white
  cv::rectangle(img, cv::Rect(origin, box), cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int col = static_cast<int>(i) / rows;
    const int row = static_cast<int>(i) % rows;
    const int x = origin.x + font / 2 + col * entry_width;
    const int y = origin.y + font / 2 + row * line_height + line_height / 2;
    const int width = std::max(2, static_cast<int>(std::lround(entries[i]->width)) + 1);
    if (entries[i]->dashed) {
      dashed_line(img, {double(x), double(y)}, {double(x + swatch), double(y)}, entries[i]->colour,
                  width, 8, 5);
    } else {
      cv::line(img, {x, y}, {x + swatch, y}, entries[i]->colour, width, cv::LINE_AA);
    }
    draw_text(img, entries[i]->label, {x + swatch + font / 2, y + font * 2 / 5}, font, kInk);
  }
}

}  // namespace

cv::Scalar palette(int i) {
  // Okabe-Ito: blue, vermillion, bluish green, reddish purple, orange, sky blue, yellow, black.
  static const cv::Scalar colours[] = {{178, 114, 0},   {0, 94, 213},  {115, 158, 0},
                                       {167, 121, 204}, {0, 159, 230}, {233, 180, 86},
                                       {66, 228, 240},  {60, 60, 60}};
  const int n = static_cast<int>(std::size(colours));
  return colours[((i % n) + n) % n];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(t);
  return ticks;
}

cv::Mat render_line_plot(const LinePlot& plot) {
  const int font = std::max(14, plot.size.height / 36);
  cv::Mat img(plot.size.height, plot.size.width, CV_8UC3, cv::Scalar::all(255));
  const Ranges range = data_ranges(plot);
  const Ticks ticks = ticks_for(range);
  const Frame frame{plot_area(plot, ticks, font), range};
  draw_grid_and_ticks(img, frame, ticks, font);
  cv::Mat canvas = img(frame.area);  // everything drawn on it is clipped to the plot area
  draw_vertical_lines_in_area(canvas, plot.vertical_lines, frame);
  draw_series_in_area(canvas, plot.series, frame);
  draw_markers_in_area(canvas, plot.markers, frame, font);
  draw_vertical_line_labels(img, plot.vertical_lines, frame, font);
  cv::rectangle(img, frame.area, kInk, 2, cv::LINE_AA);
  draw_axis_labels_and_title(img, plot, frame.area, font);
  draw_legend(img, plot, frame.area, font);
  return img;
}

void write_png(const std::string& path, const cv::Mat& bgr) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot write PNG ({})", path, e.err));
  }
  if (!ok) throw std::runtime_error(fmt::format("{}: cannot write PNG", path));
}

cv::Mat stack_vertically(const std::vector<cv::Mat>& images) {
  int width = 0, height = 0;
  for (const auto& m : images) {
    width = std::max(width, m.cols);
    height += m.rows;
  }
  cv::Mat out(std::max(height, 1), std::max(width, 1), CV_8UC3, cv::Scalar::all(255));
  int y = 0;
  for (const auto& m : images) {
    m.copyTo(out(cv::Rect((width - m.cols) / 2, y, m.cols, m.rows)));
    y += m.rows;
  }
  return out;
}

}  // namespace uvd::report
