#pragma once
/// @file What the fuzz targets and the seed corpus share: the stream, episode and task names the
/// daemon targets set up, small test images and valid messages of every input type.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "bot_core/image_t.hpp"
#include "daemon/encode/encoder.h"
#include "uvd/control_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::fuzz {

/// The stored task every daemon target's library holds.
inline constexpr const char* kTaskId = "fuzz_task";
/// The stream with an open demo (frame target) and its episode.
inline constexpr const char* kDemoStream = "demo";
inline constexpr const char* kDemoEpisode = "fuzz_demo";
/// The stream following kTaskId (frame target).
inline constexpr const char* kLiveStream = "live";
/// The bot_core.image_t channel of the bot_core target and the stream it is served as.
inline constexpr const char* kBotCoreChannel = "FUZZ_CAM";
inline constexpr const char* kBotCoreStream = "cam";

/// A small RGB test image (smooth gradient with a square whose place depends on `seed`).
cv::Mat test_image(int width, int height, int seed);

/// A valid task of `frames` frames embedded with `encoder`, two subgoals.
uvd::task_t test_task(encode::Encoder& encoder, const std::string& id, int frames = 4);

/// A frame of `stream` carrying `image` (an image_data_t encoding).
uvd::frame_t frame_message(const std::string& stream, const std::string& episode, int index,
                           std::int8_t role, const cv::Mat& rgb, std::int8_t encoding);

/// A control command with the given fields (the rest zero or empty).
uvd::control_t control_message(const std::string& stream, std::int8_t command,
                               const std::string& episode = "", const std::string& task_id = "");

/// A bot_core.image_t of `rgb` in `pixelformat` (MJPEG, RGB, BGR or GRAY), with `metadata`
/// key/value entries.
bot_core::image_t bot_core_message(const cv::Mat& rgb, std::int32_t pixelformat, int metadata = 0);

/// The LCM encoding of a message.
template <typename Message>
std::vector<std::uint8_t> encoded(const Message& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace uvd::fuzz
