/// @file image_data_t conversions.

#include "proto_lcm/image_codec.h"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace uvd::proto {

PixelFormat pixel_format_of(std::int8_t encoding) {
  switch (encoding) {
    case uvd::image_data_t::ENCODING_JPEG:
      return PixelFormat::kJpeg;
    case uvd::image_data_t::ENCODING_PNG:
      return PixelFormat::kPng;
    case uvd::image_data_t::ENCODING_RGB8:
      return PixelFormat::kRgb8;
    case uvd::image_data_t::ENCODING_BGR8:
      return PixelFormat::kBgr8;
    case uvd::image_data_t::ENCODING_MONO8:
      return PixelFormat::kMono8;
    default:
      throw DecodeError(fmt::format(
          "image.encoding: unknown value {}; expected 1 (jpeg), 2 (png), 3 (rgb8), 4 (bgr8) or "
          "5 (mono8)",
          static_cast<int>(encoding)));
  }
}

std::int8_t encoding_from_name(const std::string& name) {
  if (name == "jpeg" || name == "jpg") return uvd::image_data_t::ENCODING_JPEG;
  if (name == "png") return uvd::image_data_t::ENCODING_PNG;
  if (name == "rgb8" || name == "raw") return uvd::image_data_t::ENCODING_RGB8;
  if (name == "bgr8") return uvd::image_data_t::ENCODING_BGR8;
  if (name == "mono8") return uvd::image_data_t::ENCODING_MONO8;
  throw std::invalid_argument(
      fmt::format("encoding '{}': expected jpeg, png, raw (rgb8), bgr8 or mono8", name));
}

cv::Mat decode(const uvd::image_data_t& image, const DecodeLimits& limits) {
  if (image.size != static_cast<int>(image.data.size()))
    throw DecodeError("image.size: differs from the number of data bytes");
  return decode_image(pixel_format_of(image.encoding), image.width, image.height, image.row_stride,
                      image.data.data(), image.data.size(), limits);
}

uvd::image_data_t encode(const cv::Mat& rgb, std::int8_t encoding, int jpeg_quality) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument("image: expected a non-empty CV_8UC3 RGB image");
  uvd::image_data_t out{};
  out.encoding = encoding;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.row_stride = 0;
  cv::Mat pixels;
  switch (encoding) {
    case uvd::image_data_t::ENCODING_JPEG:
    case uvd::image_data_t::ENCODING_PNG: {
      cv::cvtColor(rgb, pixels, cv::COLOR_RGB2BGR);
      const std::vector<int> params = encoding == uvd::image_data_t::ENCODING_JPEG
                                          ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, jpeg_quality}
                                          : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 1};
      if (!cv::imencode(encoding == uvd::image_data_t::ENCODING_JPEG ? ".jpg" : ".png", pixels,
                        out.data, params))
        throw std::runtime_error("image: OpenCV could not encode");
      break;
    }
    case uvd::image_data_t::ENCODING_RGB8:
      pixels = rgb.isContinuous() ? rgb : rgb.clone();
      out.data.assign(pixels.datastart, pixels.dataend);
      break;
    case uvd::image_data_t::ENCODING_BGR8:
      cv::cvtColor(rgb, pixels, cv::COLOR_RGB2BGR);
      out.data.assign(pixels.datastart, pixels.dataend);
      break;
    case uvd::image_data_t::ENCODING_MONO8:
      cv::cvtColor(rgb, pixels, cv::COLOR_RGB2GRAY);
      out.data.assign(pixels.datastart, pixels.dataend);
      break;
    default:
      pixel_format_of(encoding);  // throws naming the value
  }
  out.size = static_cast<int>(out.data.size());
  return out;
}

uvd::image_data_t wire_image(const cv::Mat& rgb) {
  return encode(rgb, uvd::image_data_t::ENCODING_JPEG);
}

std::vector<cv::Mat> as_on_the_wire(const std::vector<cv::Mat>& frames) {
  std::vector<cv::Mat> decoded;
  decoded.reserve(frames.size());
  for (const cv::Mat& frame : frames) decoded.push_back(decode(wire_image(frame)));
  return decoded;
}

uvd::image_data_t thumbnail(const cv::Mat& rgb, int size) {
  const double scale = std::min(1.0, static_cast<double>(size) / std::max(rgb.cols, rgb.rows));
  cv::Mat small;
  if (scale < 1.0) {
    cv::resize(rgb, small,
               cv::Size(std::max(1, static_cast<int>(rgb.cols * scale + 0.5)),
                        std::max(1, static_cast<int>(rgb.rows * scale + 0.5))),
               0, 0, cv::INTER_AREA);
  } else {
    small = rgb;
  }
  return encode(small, uvd::image_data_t::ENCODING_JPEG, 85);
}

uvd::image_data_t from_bot_core(const bot_core::image_t& image) {
  uvd::image_data_t out{};
  out.width = image.width;
  out.height = image.height;
  out.row_stride = image.row_stride;
  switch (image.pixelformat) {
    case bot_core::image_t::PIXEL_FORMAT_MJPEG:
      out.encoding = uvd::image_data_t::ENCODING_JPEG;
      out.row_stride = 0;
      break;
    case bot_core::image_t::PIXEL_FORMAT_RGB:
      out.encoding = uvd::image_data_t::ENCODING_RGB8;
      break;
    case bot_core::image_t::PIXEL_FORMAT_BGR:
      out.encoding = uvd::image_data_t::ENCODING_BGR8;
      break;
    case bot_core::image_t::PIXEL_FORMAT_GRAY:
      out.encoding = uvd::image_data_t::ENCODING_MONO8;
      break;
    default:
      throw DecodeError(fmt::format(
          "pixelformat: {} is not supported; expected MJPEG (1196444237), RGB (859981650), "
          "BGR (861030210) or GRAY (1497715271)",
          image.pixelformat));
  }
  if (image.size != static_cast<int>(image.data.size()))
    throw DecodeError("size: differs from the number of data bytes");
  out.data = image.data;
  out.size = image.size;
  return out;
}

}  // namespace uvd::proto
