#pragma once
/// @file Synthetic demonstration embeddings with known subtask boundaries, for demos, tests and
/// benchmarks. Each subtask moves the embedding from one random anchor to the next along a
/// smooth ease-in/ease-out path, with a short pause at each anchor, plus Gaussian noise.

#include <cstdint>
#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd {

/// Shape of a synthetic demonstration.
struct SyntheticDemoParams {
  int num_subtasks = 4;         ///< Number of anchor-to-anchor moves.
  int frames_per_subtask = 60;  ///< Frames of each move, pause included.
  int pause_frames = 8;         ///< Frames resting at each anchor after the move.
  int dim = 64;                 ///< Embedding dimension.
  double noise = 0.01;          ///< Standard deviation of per-value Gaussian noise.
  std::uint64_t seed = 0;       ///< Seed of the anchors and noise.
};

/// A synthetic demonstration and the frames at which each subtask ends.
struct SyntheticDemo {
  Embeddings embeddings;         ///< (num_subtasks * frames_per_subtask) x dim.
  std::vector<int> completions;  ///< Last moving frame of each subtask.
};

/// Generates a demonstration; throws std::invalid_argument naming a bad field.
SyntheticDemo synthetic_demo(const SyntheticDemoParams& params);

}  // namespace uvd
