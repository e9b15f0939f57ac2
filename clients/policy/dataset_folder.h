#pragma once
/// @file The dataset format `uvd-policy` reads: a folder of episode folders, each with its frames
/// (frames/NNNNNN.png|jpg or video.mp4) or precomputed embeddings (embeddings.npy with the
/// encoder's identity in embeddings.encoder.json), actions.npy (T x A), proprio.npy (T x P) and
/// an optional meta.json; index.json optional. A lab writes it with NumPy; `uvd-sim generate`
/// writes a special case of it (sim/episode_folder.h: meta.json with task_order, seed, num_steps
/// and completion_steps, plus object_state.npy). docs/policies.md#your-own-data describes it.
///
/// Reading never stops at the first problem: every one found is appended to a list (episode,
/// file, reason), so `uvd-policy dataset check` names them all and `train` refuses with the same
/// words.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clients/policy/demo_dataset.h"

namespace uvd::policy {

/// The names of the files a dataset may hold beyond the sim's (sim/episode_folder.h).
namespace dataset_files {
inline constexpr const char* kEmbeddings = "embeddings.npy";
/// Beside embeddings.npy, as `uvd batch run` and `uvd embed` write it: {"encoder": {"name",
/// "dim", "fingerprint"}, ...}.
inline constexpr const char* kEmbeddingsMeta = "embeddings.encoder.json";
// Keys of meta.json a lab may write (task_order, seed, completion_steps and num_steps are the
// sim's, in sim::episode_folder).
inline constexpr const char* kTask = "task";  ///< A name for the whole episode (no order).
inline constexpr const char* kFps = "fps";
inline constexpr const char* kImage = "image";  ///< {"width", "height"}: the camera image size.
}  // namespace dataset_files

/// One problem of a dataset: where it is and why.
struct DatasetProblem {
  std::string episode;  ///< Episode folder relative to the dataset; empty: the dataset itself.
  std::string file;     ///< File or folder of the episode (or of the dataset); may be empty.
  std::string reason;   ///< What is wrong.

  /// "EPISODE/FILE: REASON" (the parts that are set).
  std::string text() const;
};

/// The episode folders of dataset `dir`, relative to it: index.json's entries when it exists
/// (sim::read_dataset_index), else every subfolder (not starting with '.') that holds one of
/// actions.npy, proprio.npy, frames/, video.mp4 or embeddings.npy, in sorted order. A malformed
/// index, a listed folder that is missing and a dataset without episodes are appended to
/// `problems`. Throws std::invalid_argument if `dir` is not a folder.
std::vector<std::string> list_episodes(const std::string& dir,
                                       std::vector<DatasetProblem>& problems);

/// How much of the frames to read.
enum class FrameReading {
  kKeep,   ///< Decode every frame and keep it (training on frames).
  kCount,  ///< Decode every frame to count it and see it is readable, keep none (check).
  kSize,   ///< Decode the first frame only, for the image size (training on embeddings).
};

/// Embeddings stored in an episode folder, with the identity of the encoder that made them.
struct StoredEmbeddings {
  Embeddings values;        ///< T x D.
  std::string encoder;      ///< Encoder name ("pixel", "onnx:vip.onnx").
  std::string fingerprint;  ///< Encoder fingerprint.
};

/// An episode folder as read, before its frames are embedded.
struct DatasetEpisode {
  std::string folder;              ///< Relative to the dataset.
  std::string path;                ///< dataset/folder.
  std::vector<std::string> order;  ///< meta.json task_order, or {task}; empty if neither.
  std::uint64_t seed = 0;          ///< meta.json seed (0 if absent).
  std::optional<double> fps;       ///< meta.json fps, else the video's.
  /// meta.json completion_steps, one per entry of `order` (null: never completed); absent when
  /// the dataset has no ground truth (a lab's own data: only the sim knows it).
  std::optional<std::vector<std::optional<int>>> completion_steps;
  int width = 0;   ///< Camera image width (meta.json image, else the first frame; 0: unknown).
  int height = 0;  ///< Camera image height.
  std::string frames_source;    ///< "frames/", "video.mp4" or empty (embeddings only).
  int frame_count = -1;         ///< Frames decoded (kKeep, kCount); -1 when not counted.
  std::vector<cv::Mat> frames;  ///< RGB frames (kKeep only).
  std::optional<StoredEmbeddings> embeddings;  ///< embeddings.npy, when present and readable.
  FrameMatrix actions;                         ///< T x A (float64 files are converted).
  FrameMatrix proprio;                         ///< T x P.
  /// Number of steps T: rows of actions.npy, else of proprio.npy (0 if neither is readable).
  int steps = 0;

  /// Number of steps T.
  int size() const { return steps; }
};

/// Reads episode `folder` of dataset `dir`: meta.json (optional), actions.npy, proprio.npy,
/// object_state.npy (optional), embeddings.npy (optional) and the frames (frames/ or video.mp4;
/// required unless embeddings.npy is there). Every problem is appended to `problems`: a missing
/// or unreadable file, a dtype other than float32/float64, an array that is not 2-D, NaN or
/// infinite values, a row count that differs from actions.npy's, a frame count that differs, a
/// malformed meta.json field. The episode is usable if nothing was appended. Where the episode's
/// embeddings are of the encoder with fingerprint `embedded_with` (non-empty), its frames are
/// read as FrameReading::kSize whatever `frames` says: they need no embedding.
DatasetEpisode read_dataset_episode(const std::string& dir, const std::string& folder,
                                    FrameReading frames, std::vector<DatasetProblem>& problems,
                                    const std::string& embedded_with = "");

/// The problems of one episode against the dataset's first: a different number of action or
/// proprio entries.
void compare_episodes(const DatasetEpisode& first, const DatasetEpisode& episode,
                      std::vector<DatasetProblem>& problems);

/// Throws std::invalid_argument "OPTION: DIR: N problem(s):" with every problem on a line of its
/// own, and a pointer to `uvd-policy dataset check`, unless `problems` is empty.
void throw_if_problems(const std::string& option, const std::string& dir,
                       const std::vector<DatasetProblem>& problems);

}  // namespace uvd::policy
