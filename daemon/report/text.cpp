/// @file FreeType text rendering shared by every figure.

#include "daemon/report/text.h"

#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

namespace uvd::report {
namespace {

constexpr const char* kRegular = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kBold = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

/// The two faces, loaded once; FreeType2 objects are not thread-safe, hence the mutex.
struct Fonts {
  std::mutex mutex;
  cv::Ptr<cv::freetype::FreeType2> regular;
  cv::Ptr<cv::freetype::FreeType2> bold;
};

Fonts& fonts() {
  static Fonts* instance = [] {
    auto* f = new Fonts;
    const auto load = [](const char* path) -> cv::Ptr<cv::freetype::FreeType2> {
      if (!std::filesystem::exists(path)) return nullptr;
      try {
        auto face = cv::freetype::createFreeType2();
        face->loadFontData(path, 0);
        return face;
      } catch (const cv::Exception&) {
        return nullptr;
      }
    };
    f->regular = load(kRegular);
    f->bold = load(kBold);
    if (!f->bold) f->bold = f->regular;
    return f;
  }();
  return *instance;
}

double hershey_scale(int height) { return height / 22.0; }

}  // namespace

cv::Size text_size(const std::string& text, int height, bool bold) {
  Fonts& f = fonts();
  std::lock_guard<std::mutex> lock(f.mutex);
  int baseline = 0;
  if (auto face = bold ? f.bold : f.regular) return face->getTextSize(text, height, -1, &baseline);
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, hershey_scale(height), bold ? 2 : 1,
                         &baseline);
}

void draw_text(cv::Mat& image, const std::string& text, cv::Point origin, int height,
               const cv::Scalar& colour, Align align, bool bold, bool rotate) {
  const cv::Size size = text_size(text, height, bold);
  if (rotate) {
    // Draw horizontally on a patch, rotate it 90 degrees counter-clockwise, paste it.
    cv::Mat patch(size.height + height / 2, size.width + 4, image.type(), cv::Scalar::all(255));
    draw_text(patch, text, {2, size.height}, height, colour, Align::kLeft, bold, false);
    cv::rotate(patch, patch, cv::ROTATE_90_COUNTERCLOCKWISE);
    cv::Point top_left(origin.x - patch.cols / 2, origin.y - patch.rows / 2);
    if (align == Align::kLeft) top_left.y = origin.y - patch.rows;
    const cv::Rect target = cv::Rect(top_left, patch.size()) & cv::Rect({0, 0}, image.size());
    if (target.area() > 0) {
      const cv::Rect source(target.tl() - top_left, target.size());
      cv::Mat region = image(target);
      cv::min(region, patch(source), region);  // dark text over a light background
    }
    return;
  }
  int x = origin.x;
  if (align == Align::kCenter) x -= size.width / 2;
  if (align == Align::kRight) x -= size.width;
  Fonts& f = fonts();
  std::lock_guard<std::mutex> lock(f.mutex);
  if (auto face = bold ? f.bold : f.regular) {
    face->putText(image, text, {x, origin.y}, height, colour, -1, cv::LINE_AA, true);
    return;
  }
  cv::putText(image, text, {x, origin.y}, cv::FONT_HERSHEY_SIMPLEX, hershey_scale(height), colour,
              bold ? 2 : 1, cv::LINE_AA);
}

}  // namespace uvd::report
