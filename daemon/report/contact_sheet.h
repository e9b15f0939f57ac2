#pragma once
/// @file A contact sheet: frames in a grid, each with a caption, under a title.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uvd::report {

/// One frame of the sheet.
struct SheetTile {
  cv::Mat rgb;                 ///< CV_8UC3 RGB, any size (scaled to the tile width).
  std::string caption;         ///< First caption line (bold), e.g. "g2".
  std::string detail;          ///< Second caption line, e.g. "frame 57 - 1.90 s".
  cv::Scalar accent{0, 0, 0};  ///< BGR colour of the tile's top bar and caption.
};

/// Layout of the sheet.
struct ContactSheet {
  std::string title;             ///< Above the grid ("" = none).
  std::vector<SheetTile> tiles;  ///< In reading order.
  int columns = 0;               ///< 0 = chosen from the tile count (at most 6).
  int tile_width = 300;          ///< Pixels per tile image.
};

/// Renders the sheet as CV_8UC3 BGR on white. Throws std::invalid_argument without tiles.
cv::Mat render_contact_sheet(const ContactSheet& sheet);

}  // namespace uvd::report
