#pragma once
/// @file Demonstrations of a dataset folder (a lab's own or `uvd-sim generate`'s:
/// clients/policy/dataset_folder.h), read back and embedded with the frozen encoder: the
/// training data of the policy.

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

/// One demonstration, embedded. One thing has one name: an episode; a lab or `uvd-sim generate`
/// writes it as an episode folder (clients/policy/dataset_folder.h, sim/episode_folder.h), the
/// sim records it as a sim::Episode, and the policy trains on it as an EmbeddedEpisode (its
/// frames through the frozen encoder, or the embeddings stored beside them).
struct EmbeddedEpisode {
  std::string folder;              ///< Episode folder it was read from.
  std::vector<std::string> order;  ///< Task order (subtask names).
  std::uint64_t seed = 0;          ///< Episode seed (initial state).
  Embeddings embeddings;           ///< T x D frame embeddings.
  /// T x D' embeddings of the same frames by another encoder, the one UVD decomposes
  /// (attach_subgoal_embeddings); empty: UVD decomposes `embeddings`.
  Embeddings subgoal_embeddings;
  FrameMatrix actions;           ///< T x A, the action taken after frame t.
  FrameMatrix proprio;           ///< T x P.
  std::vector<int> completions;  ///< Ground-truth completion frames (evaluation only).
  /// Whether the completions are known (the sim's data); a lab's own data has none, so
  /// `completions` is empty and says nothing about success.
  bool has_ground_truth = true;
  /// What the embeddings come from: "frames/", "video.mp4" or "embeddings.npy" (precomputed);
  /// empty for an in-process episode.
  std::string embedded_from;
  int width = 0;   ///< Camera image width.
  int height = 0;  ///< Camera image height.

  /// Number of frames T.
  int size() const { return static_cast<int>(embeddings.rows()); }
  /// What UVD decomposes: subgoal_embeddings if attached, else embeddings.
  const Embeddings& decomposed() const {
    return subgoal_embeddings.rows() > 0 ? subgoal_embeddings : embeddings;
  }
  /// Order as "a,b,c".
  std::string order_text() const;
  /// Whether the demonstrator completed every subtask of its order (false without ground
  /// truth: unknown).
  bool complete() const { return has_ground_truth && completions.size() == order.size(); }
};

/// An episode recorded in-process (run_expert_episode), embedded like load_dataset would embed
/// its saved frames; `name` stands in for the folder in messages. With `subgoal_encoder`, its
/// embeddings of the same frames become subgoal_embeddings (as attach_subgoal_embeddings).
EmbeddedEpisode embed_episode(const sim::Episode& episode, const std::string& name,
                              encode::Encoder& encoder, encode::Encoder* subgoal_encoder = nullptr);

/// Called after each demo is loaded with (loaded, total).
using LoadProgress = std::function<void(int done, int total)>;

/// Every episode of dataset DIR (list_episodes: index.json's, else every episode subfolder), in
/// order. Each is embedded from its frames as they look on the wire (JPEG-encoded and decoded, as
/// the sim sends them to uvdd and the policy process), unless it stores embeddings of `encoder`
/// (embeddings.npy whose embeddings.encoder.json has the encoder's fingerprint): those are used
/// as they are. Throws std::invalid_argument "--data: DIR: N problems:" listing every problem
/// found (read_dataset_episode, compare_episodes, and embeddings of another encoder without
/// frames to embed instead).
std::vector<EmbeddedEpisode> load_dataset(const std::string& dir, encode::Encoder& encoder,
                                          const LoadProgress& progress = {});

/// Embeds the demos of dataset DIR (as load_dataset loaded them) with `encoder` too, into each
/// one's subgoal_embeddings: UVD then finds subgoals in that encoder's embeddings while the policy
/// keeps seeing `embeddings` (e.g. a progress encoder for the subgoals, pixels for control).
/// Throws std::invalid_argument as load_dataset, or if DIR's episodes are not `demos`.
void attach_subgoal_embeddings(std::vector<EmbeddedEpisode>& demos, const std::string& dir,
                               encode::Encoder& encoder, const LoadProgress& progress = {});

}  // namespace uvd::policy
