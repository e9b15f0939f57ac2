/// @file The batching and locking shared by every encoder.

#include "daemon/encode/encoder.h"

#include <stdexcept>

namespace uvd::encode {

Encoder::Encoder(int batch_size) : batch_size_(batch_size) {
  if (batch_size < 1) throw std::invalid_argument("batch_size: must be >= 1");
}

Embeddings Encoder::embed(const std::vector<cv::Mat>& inputs) {
  if (inputs.empty()) return Embeddings(0, dim());
  std::lock_guard<std::mutex> lock(mutex_);
  return embed_locked(inputs);
}

Embeddings Encoder::encode(const std::vector<cv::Mat>& rgb_images) {
  Embeddings out(static_cast<Eigen::Index>(rgb_images.size()), dim());
  std::vector<cv::Mat> batch;
  for (std::size_t start = 0; start < rgb_images.size(); start += batch_size_) {
    const std::size_t end = std::min(rgb_images.size(), start + batch_size_);
    batch.clear();
    for (std::size_t i = start; i < end; ++i) batch.push_back(preprocess(rgb_images[i]));
    out.middleRows(static_cast<Eigen::Index>(start), static_cast<Eigen::Index>(end - start)) =
        embed(batch);
  }
  return out;
}

void Encoder::check_forward_pass(int side) {
  const cv::Mat grey(cv::Size(side, side), CV_8UC3, cv::Scalar(127, 127, 127));
  const cv::Mat dark(grey.size(), CV_8UC3, cv::Scalar(20, 60, 100));
  if (!embed_locked({preprocess(grey), preprocess(dark)}).allFinite())
    throw std::invalid_argument("encoder " + name() + ": forward pass gave non-finite values");
}

Embedding Encoder::encode_one(const cv::Mat& rgb) {
  return embed({preprocess(rgb)}).row(0).transpose();
}

}  // namespace uvd::encode
