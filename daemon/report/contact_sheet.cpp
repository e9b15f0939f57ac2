/// @file Contact sheets.

#include "daemon/report/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "daemon/report/text.h"

namespace uvd::report {

cv::Mat render_contact_sheet(const ContactSheet& sheet) {
  if (sheet.tiles.empty()) throw std::invalid_argument("contact sheet: no tiles");
  const int n = static_cast<int>(sheet.tiles.size());
  const int columns = sheet.columns > 0
                          ? sheet.columns
                          : std::min(6, static_cast<int>(std::ceil(std::sqrt(n * 1.8))));
  const int rows = (n + columns - 1) / columns;
  const int tw = sheet.tile_width;
  // Tile image height from the tallest aspect ratio, so every row lines up.
  double aspect = 0;
  for (const auto& t : sheet.tiles)
    if (!t.rgb.empty()) aspect = std::max(aspect, static_cast<double>(t.rgb.rows) / t.rgb.cols);
  const int th = static_cast<int>(std::lround(tw * (aspect > 0 ? aspect : 0.75)));
  const int font = std::max(14, tw / 14);
  const int gap = font;
  const int bar = std::max(4, font / 4);
  const int caption_h = font * 3;
  const int title_h = sheet.title.empty() ? gap : font * 3;
  const int W = columns * tw + (columns + 1) * gap;
  const int H = title_h + rows * (bar + th + caption_h + gap) + gap;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar::all(255));
  if (!sheet.title.empty())
    draw_text(img, sheet.title, {W / 2, font * 2}, font * 5 / 4, cv::Scalar::all(30),
              Align::kCenter, true);

  for (int i = 0; i < n; ++i) {
    const SheetTile& tile = sheet.tiles[static_cast<std::size_t>(i)];
    const int x = gap + (i % columns) * (tw + gap);
    const int y = title_h + (i / columns) * (bar + th + caption_h + gap);
    cv::rectangle(img, cv::Rect(x, y, tw, bar), tile.accent, cv::FILLED);
    const cv::Rect frame_box(x, y + bar, tw, th);
    cv::rectangle(img, frame_box, cv::Scalar::all(245), cv::FILLED);
    if (!tile.rgb.empty()) {
      const double scale = std::min(static_cast<double>(tw) / tile.rgb.cols,
                                    static_cast<double>(th) / tile.rgb.rows);
      const cv::Size size(std::max(1, static_cast<int>(std::lround(tile.rgb.cols * scale))),
                          std::max(1, static_cast<int>(std::lround(tile.rgb.rows * scale))));
      cv::Mat scaled;
      cv::resize(tile.rgb, scaled, size, 0, 0, scale < 1 ? cv::INTER_AREA : cv::INTER_CUBIC);
      cv::cvtColor(scaled, scaled, cv::COLOR_RGB2BGR);
      scaled.copyTo(img(cv::Rect(x + (tw - size.width) / 2, y + bar + (th - size.height) / 2,
                                 size.width, size.height)));
    }
    cv::rectangle(img, frame_box, cv::Scalar::all(200), 1);
    draw_text(img, tile.caption, {x, y + bar + th + font + font / 3}, font, tile.accent,
              Align::kLeft, true);
    draw_text(img, tile.detail, {x, y + bar + th + 2 * font + font / 2}, font * 9 / 10,
              cv::Scalar::all(60));
  }
  return img;
}

}  // namespace uvd::report
