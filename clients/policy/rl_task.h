#pragma once
/// @file The task of reinforcement learning: one demonstration video (an episode folder as
/// `uvd-sim generate` writes it; its actions are never read), embedded with the frozen encoder as
/// its frames look on the wire and decomposed by the core as uvdd decomposes a recorded task.

#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/core/embeddings.h"
#include "daemon/encode/encoder.h"
#include "sim/subtask.h"
#include "uvd/image_data_t.hpp"

namespace uvd::policy {

/// The demonstration and its UVD subgoals.
struct TaskDemo {
  std::string folder;                          ///< The episode folder it was read from.
  std::vector<sim::Subtask> order;             ///< meta.json task order (the sim's ground truth).
  int width = 0;                               ///< Frame width of the video.
  int height = 0;                              ///< Frame height of the video.
  std::vector<uvd::image_data_t> wire_frames;  ///< The frames as sent on the wire (JPEG).
  Embeddings embeddings;                       ///< T x D embeddings of the wire frames.
  std::vector<int> subgoals;      ///< UVD subgoal frames (the last frame is the last one).
  Embeddings subgoal_embeddings;  ///< One row per subgoal, chronological.
};

/// Reads episode folder `folder` (sim/episode_folder.h: meta.json and frames/ or video.mp4),
/// sends every frame through the wire codec (JPEG, as the sim sends frames to uvdd), embeds it
/// with `encoder` and decomposes the embeddings with `params`. Throws std::invalid_argument
/// "--task-demo: FOLDER: REASON" when the folder cannot be read or has no frames.
TaskDemo load_task_demo(const std::string& folder, encode::Encoder& encoder,
                        const DecomposeParams& params);

}  // namespace uvd::policy
