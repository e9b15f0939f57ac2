/// @file make_encoder(): the encoder spec string to an encoder.

#include <fmt/format.h>

#include <stdexcept>

#include "daemon/encode/encoder.h"
#include "daemon/encode/pixel_encoder.h"

namespace uvd::encode {

std::unique_ptr<Encoder> make_encoder(const std::string& spec, const EncoderOptions& options) {
  if (options.batch_size < 1)
    throw std::invalid_argument(
        fmt::format("batch_size: must be >= 1, got {}", options.batch_size));
  if (options.threads < 0)
    throw std::invalid_argument(fmt::format("threads: must be >= 0, got {}", options.threads));
  if (spec == "pixel") return std::make_unique<PixelEncoder>(options.batch_size);
  throw std::invalid_argument(
      fmt::format("encoder '{}': unknown kind; expected 'pixel' or 'onnx:PATH'", spec));
}

}  // namespace uvd::encode
