/// @file make_encoder(): the encoder spec string to an encoder.

#include <fmt/format.h>

#include <stdexcept>

#include "daemon/encode/encoder.h"
#include "daemon/encode/onnx_encoder.h"
#include "daemon/encode/pixel_encoder.h"
#include "daemon/encode/torchscript_encoder.h"

namespace uvd::encode {

std::unique_ptr<Encoder> make_encoder(const std::string& spec, const EncoderOptions& options) {
  if (options.batch_size < 1)
    throw std::invalid_argument(
        fmt::format("batch_size: must be >= 1, got {}", options.batch_size));
  if (options.threads < 0)
    throw std::invalid_argument(fmt::format("threads: must be >= 0, got {}", options.threads));
  if (spec == "pixel") return std::make_unique<PixelEncoder>(options.batch_size);
  for (const std::string_view kind : {"onnx:", "torchscript:"}) {
    if (spec.rfind(kind, 0) != 0) continue;
    if (spec.size() == kind.size())
      throw std::invalid_argument(
          fmt::format("encoder '{}': missing the model path after '{}'", spec, kind));
    const std::string path = spec.substr(kind.size());
    if (kind == "onnx:") return std::make_unique<OnnxEncoder>(path, options);
    return std::make_unique<TorchScriptEncoder>(path, options);
  }
  throw std::invalid_argument(fmt::format(
      "encoder '{}': unknown kind; expected 'pixel', 'onnx:PATH' or 'torchscript:PATH'", spec));
}

}  // namespace uvd::encode
