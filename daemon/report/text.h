#pragma once
/// @file Antialiased text for figures: DejaVu Sans through OpenCV's FreeType module, with
/// OpenCV's Hershey font as the fallback when the font file is missing.

#include <opencv2/core.hpp>
#include <string>

namespace uvd::report {

/// Horizontal anchoring of drawn text.
enum class Align { kLeft, kCenter, kRight };

/// Width and height in pixels of `text` drawn `height` pixels tall.
cv::Size text_size(const std::string& text, int height, bool bold = false);

/// Draws `text` with its baseline-left (or centre/right, per `align`) at `origin`; `height` is
/// the font's pixel height. `rotate` draws it vertically, reading bottom-up (axis labels).
void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, int height,
               const cv::Scalar& colour, Align align = Align::kLeft, bool bold = false,
               bool rotate = false);

}  // namespace uvd::report
