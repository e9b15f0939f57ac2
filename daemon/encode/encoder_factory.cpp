/// @file make_encoder(): the encoder spec string to an encoder.

#include <fmt/format.h>

#include <stdexcept>

#include "daemon/encode/encoder.h"
#include "daemon/encode/onnx_encoder.h"
#include "daemon/encode/pixel_encoder.h"

namespace uvd::encode {

std::unique_ptr<Encoder> make_encoder(const std::string& spec, const EncoderOptions& options) {
  if (options.batch_size < 1)
    throw std::invalid_argument(
        fmt::format("batch_size: must be >= 1, got {}", options.batch_size));
  if (options.threads < 0)
    throw std::invalid_argument(fmt::format("threads: must be >= 0, got {}", options.threads));
  if (spec == "pixel") return std::make_unique<PixelEncoder>(options.batch_size);
  constexpr std::string_view kOnnx = "onnx:";
  if (spec.rfind(kOnnx, 0) == 0) {
    if (spec.size() == kOnnx.size())
      throw std::invalid_argument("encoder 'onnx:': missing the model path after 'onnx:'");
    return std::make_unique<OnnxEncoder>(spec.substr(kOnnx.size()), options);
  }
  throw std::invalid_argument(
      fmt::format("encoder '{}': unknown kind; expected 'pixel' or 'onnx:PATH'", spec));
}

}  // namespace uvd::encode
