#pragma once
/// @file The built-in training-free encoder: a blurred thumbnail, mean-removed, L2-normalised.

#include "daemon/encode/encoder.h"

namespace uvd::encode {

/// Pixel encoder: area-downsample to 32 x 32 (an antialiasing box filter), Gaussian blur
/// (sigma 2 thumbnail pixels) against sensor noise and jitter, which also keeps the distance
/// to a goal frame decreasing while an object moves towards its goal position, flatten RGB in [0,1]
/// (D = 3072), subtract the mean and L2-normalise (invariant to global brightness offset and
/// contrast). Good for a fixed camera; not invariant to viewpoint or lighting changes.
class PixelEncoder : public Encoder {
 public:
  /// Thumbnail side length.
  static constexpr int kSide = 32;
  /// Gaussian blur sigma in thumbnail pixels.
  static constexpr double kBlurSigma = 2.0;

  /// `batch_size` as in EncoderOptions.
  explicit PixelEncoder(int batch_size = 16);

  const std::string& name() const override { return name_; }
  int dim() const override { return kSide * kSide * 3; }
  const std::string& fingerprint() const override { return fingerprint_; }
  /// Returns the 1 x 3072 float embedding itself.
  cv::Mat preprocess(const cv::Mat& rgb) const override;

 private:
  Embeddings embed_locked(const std::vector<cv::Mat>& inputs) override;

  std::string name_ = "pixel";
  std::string fingerprint_;
};

}  // namespace uvd::encode
