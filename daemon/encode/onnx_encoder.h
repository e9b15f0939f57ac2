#pragma once
/// @file An ONNX image encoder run by OpenCV dnn, configured by its JSON sidecar.

#include <opencv2/dnn.hpp>

#include "daemon/encode/sidecar_encoder.h"

namespace uvd::encode {

/// ONNX encoder: preprocessing from the sidecar's preset, inference with OpenCV dnn (CPU).
class OnnxEncoder : public SidecarEncoder {
 public:
  /// Loads `model_path` and its sidecar, then runs one forward pass on a batch of two to check
  /// that the graph takes batches and the output exists with the declared dimension. A failing
  /// forward pass, then or later, throws std::invalid_argument naming the model. `options.threads`
  /// > 0 sets OpenCV's (process-wide) thread count. Throws std::invalid_argument naming the file
  /// and the reason.
  OnnxEncoder(const std::string& model_path, const EncoderOptions& options);

 private:
  Embeddings embed_locked(const std::vector<cv::Mat>& inputs) override;

  cv::dnn::Net net_;
};

}  // namespace uvd::encode
