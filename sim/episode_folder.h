#pragma once
/// @file The episode folder format, written and read here only: one folder per episode with
/// the frames (frames/NNNNNN.png or video.mp4), actions.npy, proprio.npy, object_state.npy and
/// meta.json; a dataset is a folder of episode folders listed in index.json. `uvd-sim generate`
/// and `record` write it, `uvd-policy` reads it back (clients/policy/demo_dataset).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/episode.h"

namespace uvd::sim {

/// The names in an episode folder and in index.json.
namespace episode_folder {
inline constexpr const char* kMeta = "meta.json";
inline constexpr const char* kFrames = "frames";  ///< Folder of NNNNNN.png.
inline constexpr const char* kVideo = "video.mp4";
inline constexpr const char* kActions = "actions.npy";
inline constexpr const char* kProprio = "proprio.npy";
inline constexpr const char* kObjectState = "object_state.npy";
inline constexpr const char* kIndex = "index.json";  ///< In the dataset folder.
// Keys of meta.json (and, for task_order, seed, num_steps and success, of index.json entries).
inline constexpr const char* kTaskOrder = "task_order";
inline constexpr const char* kSeed = "seed";
inline constexpr const char* kNumSteps = "num_steps";
inline constexpr const char* kCompletionSteps = "completion_steps";
inline constexpr const char* kSuccess = "success";
inline constexpr const char* kFolder = "folder";  ///< index.json: the episode's folder name.
}  // namespace episode_folder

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

/// Reads an episode folder written by write_episode: task order, seed and completion steps
/// from meta.json, the frames (frames/ or video.mp4, RGB), actions, proprioception and object
/// state (`failed` is not stored: empty). Throws std::invalid_argument naming the file and the
/// reason (missing, malformed, or sizes that disagree with meta.json's num_steps).
Episode read_episode(const std::string& dir);

/// One entry of a dataset's index.json.
struct DatasetEntry {
  std::string folder;      ///< Episode folder, relative to the dataset folder.
  std::string task_order;  ///< "a,b,c".
  std::uint64_t seed = 0;  ///< Episode seed.
  int num_steps = 0;       ///< Frames.
  bool success = false;    ///< Every subtask of the order completed.
};

/// The index entry of `episode` stored in `folder`.
DatasetEntry dataset_entry(const Episode& episode, const std::string& folder);

/// Writes DIR/index.json. Throws std::runtime_error naming the file on failure.
void write_dataset_index(const std::string& dir, const std::vector<DatasetEntry>& entries);

/// Reads DIR/index.json (every entry needs its folder; the other keys are informative and may
/// be missing). Throws std::invalid_argument naming the file: missing, not JSON, not a
/// non-empty list, or an entry without "folder".
std::vector<DatasetEntry> read_dataset_index(const std::string& dir);

}  // namespace uvd::sim
