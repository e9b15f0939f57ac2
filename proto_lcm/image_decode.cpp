/// @file Image decoding (PNG with OpenCV, JPEG with libjpeg, warnings as errors), with header
/// checks before any pixel is decoded.

#include "proto_lcm/image_decode.h"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "proto_lcm/jpeg_strict.h"

namespace uvd::proto {
namespace {

struct Size2 {
  std::int64_t width = 0;
  std::int64_t height = 0;
};

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

bool is_png(const std::uint8_t* data, std::size_t size) {
  return size >= 8 && std::equal(kPngSignature, kPngSignature + 8, data);
}

bool is_jpeg(const std::uint8_t* data, std::size_t size) {
  return size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF;
}

// PNG: the IHDR chunk must come first and holds width and height.
Size2 png_header_size(const std::uint8_t* data, std::size_t size) {
  if (size < 33) throw DecodeError("png: truncated before the end of the IHDR header");
  if (be32(data + 8) != 13 || std::string(reinterpret_cast<const char*>(data + 12), 4) != "IHDR")
    throw DecodeError("png: corrupt, first chunk is not IHDR");
  return {be32(data + 16), be32(data + 20)};
}

// JPEG: walks the marker segments up to the first start-of-frame; also requires an end-of-image
// marker after the scan (libjpeg only warns on truncated files and returns grey rows).
Size2 jpeg_header_size(const std::uint8_t* data, std::size_t size) {
  std::size_t pos = 2;
  std::optional<Size2> frame;
  while (true) {
    if (pos + 4 > size) throw DecodeError("jpeg: truncated inside the header");
    if (data[pos] != 0xFF)
      throw DecodeError(fmt::format("jpeg: corrupt, no marker at byte {}", pos));
    const std::uint8_t marker = data[pos + 1];
    if (marker == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    const std::size_t length = (std::size_t{data[pos + 2]} << 8) | data[pos + 3];
    if (length < 2 || pos + 2 + length > size)
      throw DecodeError("jpeg: truncated inside the header");
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 8) throw DecodeError("jpeg: corrupt start-of-frame segment");
      frame = Size2{(std::int64_t{data[pos + 7]} << 8) | data[pos + 8],
                    (std::int64_t{data[pos + 5]} << 8) | data[pos + 6]};
    }
    pos += 2 + length;
    if (marker == 0xDA) break;  // start of scan: entropy-coded data follows
  }
  if (!frame) throw DecodeError("jpeg: corrupt, no start-of-frame before the scan");
  // In entropy-coded data 0xFF is always followed by 0x00 or a marker, so FF D9 is the end.
  bool end_found = false;
  for (std::size_t i = pos; i + 1 < size; ++i) {
    if (data[i] == 0xFF && data[i + 1] == 0xD9) {
      end_found = true;
      break;
    }
  }
  if (!end_found) throw DecodeError("jpeg: truncated, no end-of-image marker");
  return *frame;
}

void check_pixels(std::int64_t width, std::int64_t height, const DecodeLimits& limits,
                  const char* what) {
  if (width <= 0 || height <= 0)
    throw DecodeError(
        fmt::format("{}: width and height must be positive, got {}x{}", what, width, height));
  // A PNG header's sizes are 32-bit: their product can overflow 64 bits, the quotient cannot.
  if (width > limits.max_pixels / height)
    throw DecodeError(fmt::format("{}: {}x{} = {:.0f} pixels exceeds the cap of {}", what, width,
                                  height, static_cast<double>(width) * static_cast<double>(height),
                                  limits.max_pixels));
}

cv::Mat decode_compressed(PixelFormat format, int width, int height, const std::uint8_t* data,
                          std::size_t size, const DecodeLimits& limits) {
  const char* name = to_string(format);
  const bool png = format == PixelFormat::kPng;
  if (png ? !is_png(data, size) : !is_jpeg(data, size))
    throw DecodeError(fmt::format("{}: corrupt, bytes do not start with a {} signature", name,
                                  png ? "PNG" : "JPEG"));
  const Size2 header = png ? png_header_size(data, size) : jpeg_header_size(data, size);
  check_pixels(header.width, header.height, limits, name);
  if ((width != 0 && width != header.width) || (height != 0 && height != header.height))
    throw DecodeError(fmt::format("{}: declared size {}x{} does not match the file's {}x{}", name,
                                  width, height, header.width, header.height));
  cv::Mat rgb;
  if (png) {
    const cv::Mat buffer(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
    cv::Mat bgr;
    try {
      bgr = cv::imdecode(buffer, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      throw DecodeError(fmt::format("{}: corrupt ({})", name, e.err));
    }
    if (bgr.empty()) throw DecodeError(fmt::format("{}: corrupt or truncated data", name));
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = decode_jpeg_strict(data, size);  // libjpeg's corrupt-data warnings are errors
  }
  if (rgb.cols != header.width || rgb.rows != header.height)
    throw DecodeError(fmt::format("{}: corrupt, decoded {}x{} but the header says {}x{}", name,
                                  rgb.cols, rgb.rows, header.width, header.height));
  return rgb;
}

cv::Mat decode_raw(PixelFormat format, int width, int height, int stride, const std::uint8_t* data,
                   std::size_t size, const DecodeLimits& limits) {
  const char* name = to_string(format);
  check_pixels(width, height, limits, name);
  const int channels = format == PixelFormat::kMono8 ? 1 : 3;
  const std::int64_t row_bytes = std::int64_t{width} * channels;
  if (stride == 0) stride = static_cast<int>(row_bytes);
  if (stride < row_bytes)
    throw DecodeError(fmt::format("{}: row stride {} is smaller than width * {} = {}", name, stride,
                                  channels, row_bytes));
  const std::int64_t needed = std::int64_t{stride} * (height - 1) + row_bytes;
  if (static_cast<std::int64_t>(size) < needed)
    throw DecodeError(fmt::format("{}: {} bytes given but {}x{} with stride {} needs {}", name,
                                  size, width, height, stride, needed));
  const cv::Mat view(height, width, channels == 1 ? CV_8UC1 : CV_8UC3,
                     const_cast<std::uint8_t*>(data), static_cast<std::size_t>(stride));
  cv::Mat rgb;
  switch (format) {
    case PixelFormat::kRgb8:
      rgb = view.clone();
      break;
    case PixelFormat::kBgr8:
      cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
      break;
    default:
      cv::cvtColor(view, rgb, cv::COLOR_GRAY2RGB);
      break;
  }
  return rgb;
}

}  // namespace

const char* to_string(PixelFormat format) {
  switch (format) {
    case PixelFormat::kJpeg:
      return "jpeg";
    case PixelFormat::kPng:
      return "png";
    case PixelFormat::kRgb8:
      return "rgb8";
    case PixelFormat::kBgr8:
      return "bgr8";
    case PixelFormat::kMono8:
      return "mono8";
  }
  return "unknown";
}

PixelFormat parse_pixel_format(std::string_view name) {
  if (name == "jpeg" || name == "jpg") return PixelFormat::kJpeg;
  if (name == "png") return PixelFormat::kPng;
  if (name == "rgb8") return PixelFormat::kRgb8;
  if (name == "bgr8") return PixelFormat::kBgr8;
  if (name == "mono8") return PixelFormat::kMono8;
  throw DecodeError(fmt::format(
      "encoding: unknown pixel format '{}'; expected jpeg, png, rgb8, bgr8 or mono8", name));
}

cv::Mat decode_image(PixelFormat format, int width, int height, int stride,
                     const std::uint8_t* data, std::size_t size, const DecodeLimits& limits) {
  const char* name = to_string(format);
  if (data == nullptr || size == 0) throw DecodeError(fmt::format("{}: empty image data", name));
  if (size > limits.max_bytes)
    throw DecodeError(
        fmt::format("{}: {} bytes exceeds the cap of {} bytes", name, size, limits.max_bytes));
  if (width < 0 || height < 0 || stride < 0)
    throw DecodeError(fmt::format("{}: negative width, height or stride ({}, {}, {})", name, width,
                                  height, stride));
  if (format == PixelFormat::kJpeg || format == PixelFormat::kPng)
    return decode_compressed(format, width, height, data, size, limits);
  return decode_raw(format, width, height, stride, data, size, limits);
}

cv::Mat decode_image(std::string_view format, int width, int height, int stride,
                     const std::uint8_t* data, std::size_t size, const DecodeLimits& limits) {
  return decode_image(parse_pixel_format(format), width, height, stride, data, size, limits);
}

std::optional<PixelFormat> compressed_format_of(const std::uint8_t* data, std::size_t size) {
  if (is_jpeg(data, size)) return PixelFormat::kJpeg;
  if (is_png(data, size)) return PixelFormat::kPng;
  return std::nullopt;
}

}  // namespace uvd::proto
