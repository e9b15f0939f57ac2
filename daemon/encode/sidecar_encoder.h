#pragma once
/// @file What the encoders of a model file with a JSON sidecar share (ONNX, TorchScript): the
/// name, the sidecar, the fingerprint, preprocessing by the sidecar's preset and the packing of
/// preprocessed images into one N x 3 x S x S batch.

#include <string>
#include <vector>

#include "daemon/encode/encoder.h"
#include "daemon/encode/sidecar.h"

namespace uvd::encode {

/// An encoder configured by the sidecar of its model file.
class SidecarEncoder : public Encoder {
 public:
  const std::string& name() const override { return name_; }
  int dim() const override { return sidecar_.dim; }
  const std::string& fingerprint() const override { return fingerprint_; }
  cv::Mat preprocess(const cv::Mat& rgb) const override;

  /// The sidecar the encoder was configured with.
  const Sidecar& sidecar() const { return sidecar_; }

 protected:
  /// The encoder `kind:model_path` (kind "onnx" or "torchscript"): checks that the model file
  /// exists and reads its sidecar; the fingerprint is the kind, the model's bytes, the
  /// preset's numbers and the output name. Throws std::invalid_argument naming the file and
  /// the reason.
  SidecarEncoder(const std::string& kind, const std::string& model_path,
                 const EncoderOptions& options);

  /// Copies `inputs` (each made by preprocess()) one after the other into `batch`, which holds
  /// inputs.size() x 3 x S x S floats; throws std::invalid_argument naming an input that was
  /// not made by preprocess().
  void pack(const std::vector<cv::Mat>& inputs, float* batch) const;

 private:
  std::string name_;
  Sidecar sidecar_;
  std::string fingerprint_;
};

}  // namespace uvd::encode
