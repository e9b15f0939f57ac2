/// @file The OpenCV dnn encoder.

#include "daemon/encode/onnx_encoder.h"

#include <fmt/format.h>

#include <stdexcept>

namespace uvd::encode {
OnnxEncoder::OnnxEncoder(const std::string& model_path, const EncoderOptions& options)
    : SidecarEncoder("onnx", model_path, options) {
  if (options.threads > 0) cv::setNumThreads(options.threads);
  try {
    net_ = cv::dnn::readNetFromONNX(model_path);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: OpenCV dnn cannot import the model: {}", name(), e.err));
  }
  if (net_.empty())
    throw std::invalid_argument(fmt::format("encoder {}: OpenCV dnn loaded an empty net", name()));
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // Some exports only work for a batch of one in OpenCV 4.6: the check runs a batch of two.
  check_forward_pass(sidecar().input_size);
}

Embeddings OnnxEncoder::embed_locked(const std::vector<cv::Mat>& inputs) {
  const Sidecar& spec = sidecar();
  const int s = spec.input_size;
  const int n = static_cast<int>(inputs.size());
  const int dims[] = {n, 3, s, s};
  cv::Mat blob(4, dims, CV_32F);
  pack(inputs, blob.ptr<float>());
  cv::Mat out;
  try {
    net_.setInput(blob, spec.input);
    out = net_.forward(spec.output);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: forward pass failed for a batch of {}: {}", name(), n, e.err));
  }
  if (out.total() != static_cast<std::size_t>(n) * spec.dim)
    throw std::invalid_argument(
        fmt::format("encoder {}: output '{}' has {} values per image, the sidecar says dim {}",
                    name(), spec.output, out.total() / std::max(n, 1), spec.dim));
  Embeddings result(n, spec.dim);
  std::copy(out.ptr<float>(), out.ptr<float>() + result.size(), result.data());
  return result;
}

}  // namespace uvd::encode
