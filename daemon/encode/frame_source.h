#pragma once
/// @file Frame sources for offline decomposition: a video file or a folder of image files.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "proto_lcm/image_decode.h"

namespace uvd::encode {

/// One decoded frame.
struct Frame {
  cv::Mat rgb;                   ///< CV_8UC3 RGB.
  int index = 0;                 ///< 0-based position in the source.
  std::optional<double> time_s;  ///< Presentation time when the source knows it.
};

/// A sequence of RGB frames, read in order.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame, or nullopt at the end. Throws proto::DecodeError naming the frame on bad data.
  virtual std::optional<Frame> next() = 0;
  /// Frames per second when known.
  virtual std::optional<double> fps() const = 0;
  /// Number of frames when known in advance (videos: container estimate).
  virtual std::optional<int> frame_count() const = 0;
  /// What is being read, for messages.
  virtual const std::string& description() const = 0;
};

/// Opens a video with OpenCV's FFmpeg backend. Throws proto::DecodeError if the file is missing,
/// not a video OpenCV can read, or its frames exceed the pixel cap.
std::unique_ptr<FrameSource> open_video(const std::string& path,
                                        const proto::DecodeLimits& limits = {});

/// Opens a folder of JPEG/PNG files (extensions .jpg .jpeg .png, any case), read in natural
/// order (frame2.png before frame10.png); `fps` is attached to the frames if given. Throws
/// proto::DecodeError if the folder is missing or holds no image file.
std::unique_ptr<FrameSource> open_frames_dir(const std::string& path,
                                             std::optional<double> fps = std::nullopt,
                                             const proto::DecodeLimits& limits = {});

/// Natural order: digit runs compare by value, everything else byte-wise; ties by length.
bool natural_less(const std::string& a, const std::string& b);

}  // namespace uvd::encode
