/// @file The pixel encoder.

#include "daemon/encode/pixel_encoder.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "daemon/encode/hash.h"

namespace uvd::encode {

PixelEncoder::PixelEncoder(int batch_size)
    : Encoder(batch_size),
      fingerprint_(fingerprint_of(
          {"uvd-pixel-v1", "area 32x32", "gauss sigma 2", "rgb/255 minus mean, l2"})) {}

cv::Mat PixelEncoder::preprocess(const cv::Mat& rgb) const {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument("image: expected a non-empty 8-bit 3-channel RGB image");
  cv::Mat small;
  cv::resize(rgb, small, {kSide, kSide}, 0, 0, cv::INTER_AREA);
  cv::Mat value;
  small.convertTo(value, CV_32FC3, 1.0 / 255.0);
  cv::GaussianBlur(value, value, {0, 0}, kBlurSigma, kBlurSigma, cv::BORDER_REFLECT_101);
  cv::Mat flat = value.reshape(1, 1).clone();
  flat -= cv::mean(flat)[0];
  const double norm = cv::norm(flat);
  if (norm > 0) flat /= norm;
  return flat;
}

Embeddings PixelEncoder::embed_locked(const std::vector<cv::Mat>& inputs) {
  Embeddings out(static_cast<Eigen::Index>(inputs.size()), dim());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const cv::Mat& row = inputs[i];
    if (row.type() != CV_32FC1 || row.total() != static_cast<std::size_t>(dim()))
      throw std::invalid_argument("pixel encoder: input was not made by preprocess()");
    out.row(static_cast<Eigen::Index>(i)) =
        Eigen::Map<const Eigen::RowVectorXf>(row.ptr<float>(), dim());
  }
  return out;
}

}  // namespace uvd::encode
