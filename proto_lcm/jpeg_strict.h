#pragma once
/// @file JPEG decoding with libjpeg directly, where every warning is an error: libjpeg only warns
/// about corrupt entropy-coded data and premature ends (and fills the picture with grey or
/// garbage), which OpenCV's imdecode passes through as a successful decode.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

namespace uvd::proto {

/// Decodes a JPEG into an RGB image (CV_8UC3). Throws DecodeError ("jpeg: corrupt (REASON)")
/// on any libjpeg error or warning. The caller checks the header and the pixel cap first.
cv::Mat decode_jpeg_strict(const std::uint8_t* data, std::size_t size);

}  // namespace uvd::proto
