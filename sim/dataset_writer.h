#pragma once
/// @file Episodes on disk: one folder each with the video, actions.npy, proprio.npy,
/// object_state.npy and meta.json.

#include <nlohmann/json.hpp>
#include <string>

#include "sim/episode.h"

namespace uvd::sim {

/// How the frames of an episode are stored.
enum class VideoFormat {
  kPng,  ///< frames/000000.png ... (lossless; `uvd decompose --frames DIR/frames`).
  kMp4,  ///< video.mp4, MPEG-4 Part 2 at 15 fps (`uvd decompose --video DIR/video.mp4`).
};

/// Parses "png" or "mp4"; throws std::invalid_argument naming `option`.
VideoFormat parse_video_format(const std::string& text, const std::string& option);

/// meta.json's content: task order, seed, completion steps (by name and in order), sizes,
/// field names and the control rate.
nlohmann::json episode_meta(const Episode& episode);

/// Writes `episode` into `dir` (created if missing). Throws std::runtime_error naming the file
/// that could not be written.
void write_episode(const Episode& episode, const std::string& dir, VideoFormat format);

}  // namespace uvd::sim
