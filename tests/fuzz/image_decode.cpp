/// @file Fuzz target: the wire-image decoder and the preprocessing of what it decodes (every
/// built-in preset and the pixel encoder). Input: format byte (image_data_t encoding), preset
/// byte, width, height and row stride (little-endian int16 each), then the image bytes.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>

#include "daemon/encode/pixel_encoder.h"
#include "daemon/encode/preset.h"
#include "proto_lcm/image_codec.h"

namespace {

constexpr std::size_t kHeader = 8;

std::int16_t int16_at(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

// Every value finite: preprocessing must never turn pixels into NaN or infinity.
void require_finite(const cv::Mat& m) {
  if (!cv::checkRange(m)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uvd;
  if (size < kHeader) return 0;
  static encode::PixelEncoder pixel_encoder;
  uvd::image_data_t image{};
  image.encoding = static_cast<std::int8_t>(data[0]);
  const auto& presets = encode::builtin_presets();
  const encode::Preset& preset = presets[data[1] % presets.size()];
  image.width = int16_at(data + 2);
  image.height = int16_at(data + 4);
  image.row_stride = int16_at(data + 6);
  image.data.assign(data + kHeader, data + size);
  image.size = static_cast<int>(image.data.size());
  proto::DecodeLimits limits;
  limits.max_pixels = 1 << 21;  // keeps each execution fast; the cap's check is the same
  (void)proto::compressed_format_of(image.data.data(), image.data.size());
  cv::Mat rgb;
  try {
    rgb = proto::decode(image, limits);
  } catch (const proto::DecodeError&) {
    return 0;
  }
  if (rgb.type() != CV_8UC3 || !rgb.isContinuous() || rgb.empty()) std::abort();
  const cv::Mat input = encode::preprocess(rgb, preset);
  if (input.total() != static_cast<std::size_t>(3 * preset.input_size * preset.input_size))
    std::abort();
  require_finite(input);
  require_finite(pixel_encoder.preprocess(rgb));
  return 0;
}
