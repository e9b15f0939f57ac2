#pragma once
/// @file Demonstrations written by `uvd-sim generate`, read back and embedded with the frozen
/// encoder: the training data of the policy.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"
#include "daemon/encode/encoder.h"

namespace uvd::sim {
struct Episode;
}

namespace uvd::policy {

/// Row-major float matrix (one row per frame), like the dataset's .npy files.
using FrameMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One demonstration, embedded. One thing has one name: an episode; `uvd-sim generate` writes
/// it as an episode folder (sim/episode_folder.h), the sim records it as a sim::Episode, and the
/// policy trains on it as an EmbeddedEpisode (its frames through the frozen encoder).
struct EmbeddedEpisode {
  std::string folder;              ///< Episode folder it was read from.
  std::vector<std::string> order;  ///< Task order (subtask names).
  std::uint64_t seed = 0;          ///< Episode seed (initial state).
  Embeddings embeddings;           ///< T x D frame embeddings.
  FrameMatrix actions;             ///< T x A, the action taken after frame t.
  FrameMatrix proprio;             ///< T x P.
  std::vector<int> completions;    ///< Ground-truth completion frames (evaluation only).
  int width = 0;                   ///< Camera image width.
  int height = 0;                  ///< Camera image height.

  /// Number of frames T.
  int size() const { return static_cast<int>(embeddings.rows()); }
  /// Order as "a,b,c".
  std::string order_text() const;
  /// Whether the demonstrator completed every subtask of its order.
  bool complete() const { return completions.size() == order.size(); }
};

/// Reads one episode folder (sim::read_episode: meta.json, actions.npy, proprio.npy and frames/
/// or video.mp4) and embeds its frames as they look on the wire (JPEG-encoded and decoded, as the
/// sim sends them to uvdd and the policy process). Throws std::invalid_argument naming the file and
/// the reason.
EmbeddedEpisode load_episode(const std::string& folder, encode::Encoder& encoder);

/// An episode recorded in-process (run_expert_episode), embedded like load_episode would embed its
/// saved frames; `name` stands in for the folder in messages.
EmbeddedEpisode embed_episode(const sim::Episode& episode, const std::string& name,
                              encode::Encoder& encoder);

/// Called after each demo is loaded with (loaded, total).
using LoadProgress = std::function<void(int done, int total)>;

/// Every episode listed in DIR/index.json (sim::read_dataset_index; written by `uvd-sim
/// generate`), in index order.
/// Throws std::invalid_argument if the index is missing or an episode is bad.
std::vector<EmbeddedEpisode> load_dataset(const std::string& dir, encode::Encoder& encoder,
                                          const LoadProgress& progress = {});

}  // namespace uvd::policy
