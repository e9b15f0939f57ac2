#pragma once
/// @file Reading JPEG and PNG image files with the wire decoder's checks and caps.

#include <opencv2/core.hpp>
#include <string>

#include "proto_lcm/image_decode.h"

namespace uvd::encode {

/// Reads and decodes an image file (JPEG or PNG, detected from its bytes) to RGB uint8.
/// Throws proto::DecodeError naming the path and the reason.
cv::Mat read_image_file(const std::string& path, const proto::DecodeLimits& limits = {});

}  // namespace uvd::encode
