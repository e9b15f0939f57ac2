/// @file Video (OpenCV videoio, FFmpeg) and image-folder frame sources.

#include "daemon/encode/frame_source.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "daemon/encode/image_file.h"

namespace uvd::encode {
namespace {

// FFmpeg prints its own reasons on stderr ("[mov,mp4,...] moov atom not found") beside the
// DecodeError that says which file is unreadable. OpenCV reads this level when its FFmpeg backend
// starts (the first video opened); one set by the user stays.
void silence_ffmpeg_log() {
  static std::once_flag once;
  std::call_once(once, [] { ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0); });  // AV_LOG_QUIET
}

class VideoSource : public FrameSource {
 public:
  VideoSource(const std::string& path, const proto::DecodeLimits& limits) : description_(path) {
    silence_ffmpeg_log();
    if (!std::filesystem::is_regular_file(path))
      throw proto::DecodeError(fmt::format("video {}: file not found", path));
    // FFmpeg reads a still image as a one-frame video: nothing to decompose.
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const char* image : {".png", ".jpg", ".jpeg", ".bmp", ".webp", ".tif", ".tiff"})
      if (ext == image)
        throw proto::DecodeError(fmt::format(
            "video {}: is an image, not a video (a folder of frames: --frames DIR)", path));
    if (!capture_.open(path, cv::CAP_FFMPEG))
      throw proto::DecodeError(
          fmt::format("video {}: not a video the FFmpeg backend can read", path));
    const auto width = static_cast<std::int64_t>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    const auto height = static_cast<std::int64_t>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (width * height > limits.max_pixels)
      throw proto::DecodeError(fmt::format("video {}: {}x{} frames exceed the cap of {} pixels",
                                           path, width, height, limits.max_pixels));
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    if (std::isfinite(fps) && fps > 0) fps_ = fps;
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (std::isfinite(count) && count > 0) count_ = static_cast<int>(count);
  }

  std::optional<Frame> next() override {
    cv::Mat bgr;
    if (!capture_.read(bgr) || bgr.empty()) return std::nullopt;
    Frame frame;
    frame.index = index_++;
    // The position, unless it does not move forward: while FFmpeg flushes the frames it held
    // back for B-frames at the end, OpenCV reports 0.
    const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    if (std::isfinite(ms) && ms >= 0 && (!last_time_s_ || ms / 1000.0 > *last_time_s_)) {
      frame.time_s = ms / 1000.0;
    } else if (fps_) {
      frame.time_s = frame.index / *fps_;
    }
    if (frame.time_s) last_time_s_ = frame.time_s;
    if (bgr.type() == CV_8UC1) {
      cv::cvtColor(bgr, frame.rgb, cv::COLOR_GRAY2RGB);
    } else {
      cv::cvtColor(bgr, frame.rgb, cv::COLOR_BGR2RGB);
    }
    return frame;
  }

  std::optional<double> fps() const override { return fps_; }
  std::optional<int> frame_count() const override { return count_; }
  const std::string& description() const override { return description_; }

 private:
  std::string description_;
  cv::VideoCapture capture_;
  std::optional<double> fps_;
  std::optional<int> count_;
  std::optional<double> last_time_s_;
  int index_ = 0;
};

class FramesDirSource : public FrameSource {
 public:
  FramesDirSource(const std::string& path, std::optional<double> fps,
                  const proto::DecodeLimits& limits)
      : description_(path), fps_(fps), limits_(limits) {
    if (!std::filesystem::is_directory(path))
      throw proto::DecodeError(fmt::format("frames {}: not a directory", path));
    for (const auto& entry : std::filesystem::directory_iterator(path)) {
      if (!entry.is_regular_file()) continue;
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") files_.push_back(entry.path().string());
    }
    if (files_.empty())
      throw proto::DecodeError(fmt::format("frames {}: no .png/.jpg/.jpeg files", path));
    std::sort(files_.begin(), files_.end(), natural_less);
  }

  std::optional<Frame> next() override {
    if (index_ >= files_.size()) return std::nullopt;
    Frame frame;
    frame.index = static_cast<int>(index_);
    frame.rgb = read_image_file(files_[index_], limits_);
    if (fps_) frame.time_s = frame.index / *fps_;
    ++index_;
    return frame;
  }

  std::optional<double> fps() const override { return fps_; }
  std::optional<int> frame_count() const override { return static_cast<int>(files_.size()); }
  const std::string& description() const override { return description_; }

 private:
  std::string description_;
  std::optional<double> fps_;
  proto::DecodeLimits limits_;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_video(const std::string& path,
                                        const proto::DecodeLimits& limits) {
  return std::make_unique<VideoSource>(path, limits);
}

std::unique_ptr<FrameSource> open_frames_dir(const std::string& path, std::optional<double> fps,
                                             const proto::DecodeLimits& limits) {
  if (fps && !(std::isfinite(*fps) && *fps > 0))
    throw proto::DecodeError(fmt::format("fps: must be positive, got {}", *fps));
  return std::make_unique<FramesDirSource>(path, fps, limits);
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  std::size_t j = 0;
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i;
      std::size_t je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare by value: strip leading zeros, then length, then digits.
      std::size_t is = i;
      std::size_t js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int cmp = a.compare(is, ie - is, b, js, je - js);
      if (cmp != 0) return cmp < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

}  // namespace uvd::encode
