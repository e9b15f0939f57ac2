#pragma once
/// @file A TorchScript image encoder run by libtorch (CPU), configured by the same JSON sidecar
/// as an ONNX model. The header is torch-free: only torchscript_encoder.cpp includes libtorch.

#include <memory>

#include "daemon/encode/sidecar_encoder.h"

namespace uvd::encode {

/// TorchScript encoder: preprocessing from the sidecar's preset, inference with libtorch.
/// The module's forward takes an N x 3 x S x S float tensor and returns the N x dim embedding
/// tensor (the sidecar's "output" names it; it is part of the fingerprint, as for ONNX).
class TorchScriptEncoder : public SidecarEncoder {
 public:
  /// Loads `model_path` (a torch.jit.save archive) and its sidecar (`model_path` with the
  /// extension replaced by ".json"), then runs one forward pass on a batch of two to check that
  /// the output exists with the declared dimension and is finite. `options.threads` > 0 sets
  /// libtorch's (process-wide) intra-op thread count. Throws std::invalid_argument naming the
  /// file and the reason.
  TorchScriptEncoder(const std::string& model_path, const EncoderOptions& options);
  ~TorchScriptEncoder() override;

 private:
  struct Module;
  Embeddings embed_locked(const std::vector<cv::Mat>& inputs) override;

  std::unique_ptr<Module> module_;
};

}  // namespace uvd::encode
