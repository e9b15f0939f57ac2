#pragma once
/// @file Image decoding for the wire: JPEG/PNG bytes and raw rgb8/bgr8/mono8 buffers to RGB uint8,
/// with caps checked before any pixel is decoded. Needs OpenCV core/imgproc/imgcodecs only.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace uvd::proto {

/// How the bytes of an image are laid out.
enum class PixelFormat {
  kJpeg,   ///< JPEG file bytes.
  kPng,    ///< PNG file bytes.
  kRgb8,   ///< Raw 8-bit R,G,B per pixel.
  kBgr8,   ///< Raw 8-bit B,G,R per pixel (OpenCV order).
  kMono8,  ///< Raw 8-bit grey.
};

/// The wire name of a format: "jpeg", "png", "rgb8", "bgr8", "mono8".
const char* to_string(PixelFormat format);

/// Parses a wire name (case-sensitive; "jpg" is accepted for "jpeg"). Throws DecodeError.
PixelFormat parse_pixel_format(std::string_view name);

/// Bad image input; the message names the field and the reason.
struct DecodeError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Caps that protect the decoder from absurd inputs.
struct DecodeLimits {
  /// Largest accepted width * height, declared or found in a compressed header.
  std::int64_t max_pixels = 40'000'000;
  /// Largest accepted buffer size in bytes.
  std::size_t max_bytes = 256u << 20;
};

/// Decodes one image to a continuous CV_8UC3 RGB matrix that owns its pixels.
///
/// For raw formats `width` and `height` are required and `stride` is the row pitch in bytes
/// (0 = tightly packed); `size` must cover `stride * (height - 1) + width * channels` bytes.
/// For JPEG/PNG, `width`/`height` may be 0 (not declared); if declared they must match the
/// file, and `stride` is ignored. The pixel cap is checked from the declared size and from
/// the compressed header before any pixel is decoded. mono8 is replicated to three channels.
/// Throws DecodeError naming the reason (empty, truncated, corrupt, size mismatch, too large).
cv::Mat decode_image(PixelFormat format, int width, int height, int stride,
                     const std::uint8_t* data, std::size_t size, const DecodeLimits& limits = {});

/// Same as above with the format given by its wire name.
cv::Mat decode_image(std::string_view format, int width, int height, int stride,
                     const std::uint8_t* data, std::size_t size, const DecodeLimits& limits = {});

/// kJpeg or kPng if `data` starts with a JPEG or PNG signature, else nullopt.
std::optional<PixelFormat> compressed_format_of(const std::uint8_t* data, std::size_t size);

}  // namespace uvd::proto
