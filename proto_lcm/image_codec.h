#pragma once
/// @file The wire-image codec: uvd.image_data_t / bot_core.image_t <-> OpenCV RGB images.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

// An installed header: it includes the others by their public names (clients/lib/CMakeLists.txt).
#include "bot_core/image_t.hpp"
#include "uvd/image_data_t.hpp"
#include "uvd/proto/image_decode.h"

namespace uvd::proto {

/// The decoder's pixel format for an image_data_t encoding; throws DecodeError naming
/// the field for an unknown value.
PixelFormat pixel_format_of(std::int8_t encoding);

/// The image_data_t encoding for a wire name: jpeg | png | rgb8 | bgr8 | mono8 (raw aliases
/// "raw" = rgb8). Throws std::invalid_argument.
std::int8_t encoding_from_name(const std::string& name);

/// Decodes an image_data_t to RGB uint8 (CV_8UC3). Throws DecodeError.
cv::Mat decode(const uvd::image_data_t& image, const DecodeLimits& limits = {});

/// Encodes an RGB uint8 image as `encoding` (JPEG at `jpeg_quality`, PNG, or raw).
uvd::image_data_t encode(const cv::Mat& rgb, std::int8_t encoding, int jpeg_quality = 90);

/// A camera frame as the simulator sends it, in sim_observation_t and to uvdd (frame_t, as
/// Client::send_frame's default): JPEG at the default quality. The policy process and the
/// in-process evaluator embed exactly these bytes, so both use this one function.
uvd::image_data_t wire_image(const cv::Mat& rgb);

/// Frames as a receiver of wire_image() sees them: each encoded and decoded again. Whatever
/// embeds recorded frames to compare with live ones (training, task demos, reports) uses this.
std::vector<cv::Mat> as_on_the_wire(const std::vector<cv::Mat>& frames);

/// A small JPEG of an RGB image whose longer side is `size` pixels (never upscaled).
uvd::image_data_t thumbnail(const cv::Mat& rgb, int size);

/// The image of a bot_core.image_t as an image_data_t: MJPEG, RGB, BGR and GRAY are
/// supported; throws DecodeError naming the pixel format otherwise.
uvd::image_data_t from_bot_core(const bot_core::image_t& image);

}  // namespace uvd::proto
