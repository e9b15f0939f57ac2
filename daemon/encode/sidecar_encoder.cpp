/// @file The shared part of the model-file encoders.

#include "daemon/encode/sidecar_encoder.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "daemon/encode/hash.h"
#include "daemon/encode/preset.h"

namespace uvd::encode {

SidecarEncoder::SidecarEncoder(const std::string& kind, const std::string& model_path,
                               const EncoderOptions& options)
    : Encoder(options.batch_size), name_(kind + ":" + model_path) {
  if (!std::filesystem::is_regular_file(model_path))
    throw std::invalid_argument(fmt::format(
        "encoder {}: model file not found (deploy/export_encoder.py exports one, with its "
        "sidecar {}.json; see docs/encoders.md)",
        name_, model_path));
  sidecar_ = read_sidecar(sidecar_path(model_path));
  fingerprint_ = fingerprint_of(
      {kind, sha256_file_hex(model_path), preset_identity(sidecar_.preset), sidecar_.output});
}

cv::Mat SidecarEncoder::preprocess(const cv::Mat& rgb) const {
  return encode::preprocess(rgb, sidecar_.preset);
}

void SidecarEncoder::pack(const std::vector<cv::Mat>& inputs, float* batch) const {
  const int s = sidecar_.input_size;
  const std::size_t per_image = 3u * static_cast<std::size_t>(s) * static_cast<std::size_t>(s);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const cv::Mat& in = inputs[i];
    if (in.type() != CV_32F || in.total() != per_image || !in.isContinuous())
      throw std::invalid_argument(
          fmt::format("encoder {}: input {} was not made by preprocess()", name_, i));
    std::copy(in.ptr<float>(), in.ptr<float>() + per_image, batch + i * per_image);
  }
}

}  // namespace uvd::encode
