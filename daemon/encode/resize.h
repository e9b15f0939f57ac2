#pragma once
/// @file Separable resampling that reproduces torchvision's Resize(antialias=True) on tensors.

#include <opencv2/core.hpp>

namespace uvd::encode {

/// Resampling kernel.
enum class Interpolation {
  kBilinear,  ///< Triangle filter (torchvision InterpolationMode.BILINEAR).
  kBicubic,   ///< Keys cubic, a = -0.5 (torchvision InterpolationMode.BICUBIC).
};

/// Resizes a CV_32FC3 image to `out_width` x `out_height` with the algorithm of PyTorch's
/// `_upsample_{bilinear,bicubic}2d_aa` (what torchvision Resize(antialias=True) runs on float
/// tensors): the kernel support is widened by the scale factor when downscaling, weights are
/// normalised per output pixel, and the horizontal pass runs before the vertical one. Only the
/// output pixels inside `roi` (in output coordinates) are computed and returned, so a resize
/// followed by a centre crop costs the crop only. Throws std::invalid_argument on bad sizes.
cv::Mat resize_antialiased(const cv::Mat& src, int out_width, int out_height,
                           Interpolation interpolation, const cv::Rect& roi);

}  // namespace uvd::encode
