/// @file The libtorch encoder. The only file of uvd_encode that includes libtorch.

#include "daemon/encode/torchscript_encoder.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/script.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "daemon/encode/hash.h"

namespace uvd::encode {

namespace {

// The one informative line of a libtorch exception: the interpreter's "RuntimeError: ..." line
// when there is one (a TorchScript traceback ends with it), else the first line (c10::Error
// puts a C++ backtrace after it).
std::string torch_reason(const std::exception& e) {
  const std::string what = e.what();
  const std::size_t at = what.rfind("RuntimeError: ");
  const std::size_t start = at == std::string::npos ? 0 : at;
  return what.substr(start, what.find('\n', start) - start);
}

}  // namespace

struct TorchScriptEncoder::Module {
  torch::jit::Module module;
};

TorchScriptEncoder::TorchScriptEncoder(const std::string& model_path, const EncoderOptions& options)
    : Encoder(options.batch_size),
      name_("torchscript:" + model_path),
      module_(std::make_unique<Module>()) {
  if (!std::filesystem::is_regular_file(model_path))
    throw std::invalid_argument(fmt::format("encoder {}: model file not found", name_));
  sidecar_ = read_sidecar(sidecar_path(model_path));
  fingerprint_ = fingerprint_of({"torchscript", sha256_file_hex(model_path),
                                 preset_identity(sidecar_.preset), sidecar_.output});
  if (options.threads > 0) at::set_num_threads(options.threads);
  try {
    module_->module = torch::jit::load(model_path, torch::kCPU);
  } catch (const std::exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: libtorch cannot load the model: {}", name_, torch_reason(e)));
  }
  module_->module.eval();
  check_forward_pass(sidecar_.input_size);
}

TorchScriptEncoder::~TorchScriptEncoder() = default;

cv::Mat TorchScriptEncoder::preprocess(const cv::Mat& rgb) const {
  return encode::preprocess(rgb, sidecar_.preset);
}

Embeddings TorchScriptEncoder::embed_locked(const std::vector<cv::Mat>& inputs) {
  const int s = sidecar_.input_size;
  const auto n = static_cast<std::int64_t>(inputs.size());
  const std::size_t per_image = 3u * s * s;
  torch::Tensor batch = torch::empty({n, 3, s, s}, torch::kFloat32);
  for (std::int64_t i = 0; i < n; ++i) {
    const cv::Mat& in = inputs[static_cast<std::size_t>(i)];
    if (in.type() != CV_32F || in.total() != per_image || !in.isContinuous())
      throw std::invalid_argument(
          fmt::format("encoder {}: input {} was not made by preprocess()", name_, i));
    std::copy(in.ptr<float>(), in.ptr<float>() + per_image,
              batch.data_ptr<float>() + i * static_cast<std::int64_t>(per_image));
  }
  c10::IValue output;
  try {
    c10::InferenceMode inference;
    output = module_->module.forward({batch});
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("encoder {}: forward pass failed for a batch of {}: {}",
                                            name_, n, torch_reason(e)));
  }
  if (!output.isTensor())
    throw std::invalid_argument(
        fmt::format("encoder {}: forward returned a {}, expected the embedding tensor", name_,
                    output.tagKind()));
  const torch::Tensor out = output.toTensor().to(torch::kFloat32).contiguous();
  if (out.numel() != n * sidecar_.dim || out.size(0) != n)
    throw std::invalid_argument(
        fmt::format("encoder {}: output has shape {}, the sidecar says {} x dim {}", name_,
                    fmt::join(out.sizes().vec(), " x "), n, sidecar_.dim));
  Embeddings result(n, sidecar_.dim);
  std::copy(out.data_ptr<float>(), out.data_ptr<float>() + result.size(), result.data());
  return result;
}

}  // namespace uvd::encode

/// The plugin's entry point, found by make_encoder() with dlsym: a new TorchScriptEncoder (the
/// caller owns it). Throws std::invalid_argument as the constructor does.
extern "C" __attribute__((visibility("default"))) uvd::encode::Encoder*
uvd_make_torchscript_encoder(const std::string& model_path,
                             const uvd::encode::EncoderOptions& options) {
  return new uvd::encode::TorchScriptEncoder(model_path, options);
}
