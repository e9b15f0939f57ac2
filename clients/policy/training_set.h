#pragma once
/// @file The training samples of goal-conditioned behaviour cloning: every frame of the
/// demonstrations with its action, proprioception and goal label.

#include <cstdint>
#include <vector>

#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"

namespace uvd::policy {

/// Every frame of the demonstrations with its action, proprioception and goal frame.
struct TrainingSet {
  Embeddings embeddings;  ///< N x D, the frames of all demonstrations stacked.
  FrameMatrix actions;    ///< N x A.
  FrameMatrix proprio;    ///< N x P.
  std::vector<int> goal;  ///< Per row, the row of its goal frame in `embeddings`.

  /// Number of samples N.
  int size() const { return static_cast<int>(embeddings.rows()); }
};

/// Stacks `demos` with each frame's goal from goal_frames(). Throws std::invalid_argument for
/// no demos or demos of different sizes of embedding, action or proprioception.
TrainingSet make_training_set(const std::vector<Demo>& demos, const LabelMethod& method,
                              const DecomposeParams& params, std::uint64_t seed);

}  // namespace uvd::policy
