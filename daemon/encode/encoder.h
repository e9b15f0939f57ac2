#pragma once
/// @file The frozen visual encoder interface and the factory that builds one from a spec.

#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd::encode {

/// Options common to every encoder.
struct EncoderOptions {
  /// Inference threads; 0 = one per core.
  int threads = 0;
  /// Images per forward pass in encode().
  int batch_size = 16;
};

/// A frozen visual encoder: decoded RGB images in, one embedding row per image out.
///
/// preprocess() is const and safe to call from any thread (so decoding and preprocessing can
/// overlap inference); embed() and encode() may be called from several threads, calls are
/// serialised internally.
class Encoder {
 public:
  virtual ~Encoder() = default;

  /// The spec it was made from, e.g. "pixel", "onnx:/models/vip.onnx" or
  /// "torchscript:/models/dinov2.pt".
  virtual const std::string& name() const = 0;
  /// Embedding dimension D.
  virtual int dim() const = 0;
  /// Identity of weights plus preprocessing (16 hex digits): embeddings are comparable iff
  /// their fingerprints are equal.
  virtual const std::string& fingerprint() const = 0;

  /// Turns one RGB uint8 image (CV_8UC3, any size) into this encoder's network input.
  /// Throws std::invalid_argument for an empty or non-CV_8UC3 image.
  virtual cv::Mat preprocess(const cv::Mat& rgb) const = 0;
  /// Embeds inputs made by preprocess(), in one forward pass; returns N x dim().
  Embeddings embed(const std::vector<cv::Mat>& inputs);

  /// preprocess() + embed() in batches of the configured batch size; returns N x dim().
  Embeddings encode(const std::vector<cv::Mat>& rgb_images);
  /// Embedding of a single RGB image.
  Embedding encode_one(const cv::Mat& rgb);

  /// Images per forward pass used by encode().
  int batch_size() const { return batch_size_; }

 protected:
  /// `batch_size` must be >= 1.
  explicit Encoder(int batch_size);
  /// The forward pass behind embed(); called with the lock held and a non-empty batch.
  virtual Embeddings embed_locked(const std::vector<cv::Mat>& inputs) = 0;
  /// The load check of a model file: one forward pass on a batch of two different flat
  /// `side` x `side` images (so the output must exist with the declared dimension and the graph
  /// must take batches), whose values must be finite. Call it at the end of the constructor.
  /// Throws std::invalid_argument naming the encoder.
  void check_forward_pass(int side);

 private:
  int batch_size_;
  std::mutex mutex_;
};

/// Builds an encoder from a spec: "pixel" (built-in, no file), "onnx:PATH" (an ONNX model run by
/// OpenCV dnn) or "torchscript:PATH" (a TorchScript module run by libtorch, for ViTs), each with
/// its JSON sidecar next to it: PATH with the extension replaced by ".json"; or "kitchen", the
/// progress encoder uvd ships for its kitchen simulator (torchscript: of kitchen_model_path()).
/// Throws
/// std::invalid_argument naming the spec and the reason (unknown kind, missing file, bad sidecar,
/// model rejected by OpenCV dnn or libtorch).
std::unique_ptr<Encoder> make_encoder(const std::string& spec, const EncoderOptions& options = {});

/// Name of the shipped kitchen encoder's spec.
inline constexpr const char* kKitchenEncoder = "kitchen";

/// Where the shipped kitchen encoder is: the first existing of $UVD_MODEL_DIR/kitchen.pt, the
/// install's share/uvd/models/kitchen.pt (relative to the program) and the source tree's
/// sim/assets/models/kitchen.pt. Throws std::invalid_argument listing the places tried.
std::string kitchen_model_path();

}  // namespace uvd::encode
