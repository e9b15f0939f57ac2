/// @file The OpenCV dnn encoder.

#include "daemon/encode/onnx_encoder.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "daemon/encode/hash.h"

namespace uvd::encode {
OnnxEncoder::OnnxEncoder(const std::string& model_path, const EncoderOptions& options)
    : Encoder(options.batch_size), name_("onnx:" + model_path) {
  if (!std::filesystem::is_regular_file(model_path))
    throw std::invalid_argument(fmt::format("encoder {}: model file not found", name_));
  sidecar_ = read_sidecar(sidecar_path(model_path));
  fingerprint_ = fingerprint_of(
      {"onnx", sha256_file_hex(model_path), preset_identity(sidecar_.preset), sidecar_.output});
  if (options.threads > 0) cv::setNumThreads(options.threads);
  try {
    net_ = cv::dnn::readNetFromONNX(model_path);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: OpenCV dnn cannot import the model: {}", name_, e.err));
  }
  if (net_.empty())
    throw std::invalid_argument(fmt::format("encoder {}: OpenCV dnn loaded an empty net", name_));
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // Some exports only work for a batch of one in OpenCV 4.6: the check runs a batch of two.
  check_forward_pass(sidecar_.input_size);
}

cv::Mat OnnxEncoder::preprocess(const cv::Mat& rgb) const {
  return encode::preprocess(rgb, sidecar_.preset);
}

Embeddings OnnxEncoder::embed_locked(const std::vector<cv::Mat>& inputs) {
  const int s = sidecar_.input_size;
  const int n = static_cast<int>(inputs.size());
  const int dims[] = {n, 3, s, s};
  cv::Mat blob(4, dims, CV_32F);
  const std::size_t per_image = 3u * s * s;
  for (int i = 0; i < n; ++i) {
    const cv::Mat& in = inputs[static_cast<std::size_t>(i)];
    if (in.type() != CV_32F || in.total() != per_image || !in.isContinuous())
      throw std::invalid_argument(
          fmt::format("encoder {}: input {} was not made by preprocess()", name_, i));
    std::copy(in.ptr<float>(), in.ptr<float>() + per_image, blob.ptr<float>(i));
  }
  cv::Mat out;
  try {
    net_.setInput(blob, sidecar_.input);
    out = net_.forward(sidecar_.output);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: forward pass failed for a batch of {}: {}", name_, n, e.err));
  }
  if (out.total() != static_cast<std::size_t>(n) * sidecar_.dim)
    throw std::invalid_argument(
        fmt::format("encoder {}: output '{}' has {} values per image, the sidecar says dim {}",
                    name_, sidecar_.output, out.total() / std::max(n, 1), sidecar_.dim));
  Embeddings result(n, sidecar_.dim);
  std::copy(out.ptr<float>(), out.ptr<float>() + result.size(), result.data());
  return result;
}

}  // namespace uvd::encode
