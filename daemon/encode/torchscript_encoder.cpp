/// @file The libtorch encoder, built alone as the plugin libuvd_torchscript.so: the only file
/// that includes libtorch.

#include "daemon/encode/torchscript_encoder.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/script.h>

#include <algorithm>
#include <stdexcept>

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
    : SidecarEncoder("torchscript", model_path, options), module_(std::make_unique<Module>()) {
  if (options.threads > 0) at::set_num_threads(options.threads);
  try {
    module_->module = torch::jit::load(model_path, torch::kCPU);
  } catch (const std::exception& e) {
    throw std::invalid_argument(
        fmt::format("encoder {}: libtorch cannot load the model: {}", name(), torch_reason(e)));
  }
  module_->module.eval();
  check_forward_pass(sidecar().input_size);
}

TorchScriptEncoder::~TorchScriptEncoder() = default;

Embeddings TorchScriptEncoder::embed_locked(const std::vector<cv::Mat>& inputs) {
  const int s = sidecar().input_size;
  const int dim = sidecar().dim;
  const auto n = static_cast<std::int64_t>(inputs.size());
  torch::Tensor batch = torch::empty({n, 3, s, s}, torch::kFloat32);
  pack(inputs, batch.data_ptr<float>());
  c10::IValue output;
  try {
    c10::InferenceMode inference;
    output = module_->module.forward({batch});
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("encoder {}: forward pass failed for a batch of {}: {}",
                                            name(), n, torch_reason(e)));
  }
  if (!output.isTensor())
    throw std::invalid_argument(
        fmt::format("encoder {}: forward returned a {}, expected the embedding tensor", name(),
                    output.tagKind()));
  const torch::Tensor out = output.toTensor().to(torch::kFloat32).contiguous();
  if (out.numel() != n * dim || out.size(0) != n)
    throw std::invalid_argument(
        fmt::format("encoder {}: output has shape {}, the sidecar says {} x dim {}", name(),
                    fmt::join(out.sizes().vec(), " x "), n, dim));
  Embeddings result(n, dim);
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
