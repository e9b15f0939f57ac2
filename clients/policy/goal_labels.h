#pragma once
/// @file Goal labels for goal-conditioned behaviour cloning: which frame of its demonstration
/// each frame is conditioned on, and which subgoals a rollout conditioned on a demonstration
/// follows. Computed with the same core code the daemon uses (decompose, relabel, baselines).

#include <cstdint>
#include <string>
#include <vector>

#include "clients/policy/demo_dataset.h"
#include "daemon/core/decompose.h"

namespace uvd::policy {

/// How goals are labeled.
enum class LabelKind {
  kFinal,    ///< GCBC: the demonstration's last frame.
  kUvd,      ///< Relabeling: the first UVD subgoal at or after t.
  kUniform,  ///< A frame drawn within `window` steps after t (the paper's ablation).
  kRandom,   ///< 3-5 random frames of the demonstration (plus its last), relabeled like UVD.
  kOracle,   ///< Ground-truth completion frames (plus the last), relabeled like UVD.
};

/// A label method with its parameter.
struct LabelMethod {
  LabelKind kind = LabelKind::kUvd;
  int window = 0;  ///< kUniform only: W >= 1.

  /// "final", "uvd", "uniform:W", "random" or "oracle".
  std::string name() const;
};

/// Parses a LabelMethod::name(); throws std::invalid_argument naming `option` and the choices.
LabelMethod parse_label_method(const std::string& text, const std::string& option);

/// The subgoal frames of `demo` under `method`, chronological, ending on the last frame (what a
/// goal relay follows when conditioned on this demonstration). kUniform: a subgoal every W
/// frames. `seed` drives the random choices. Throws std::invalid_argument for kOracle on a demo
/// without ground truth (EmbeddedEpisode::has_ground_truth).
std::vector<int> demo_subgoals(const EmbeddedEpisode& demo, const LabelMethod& method,
                               const DecomposeParams& params, std::uint64_t seed);

/// Per frame t, the frame index of its goal (>= t). `seed` drives the random choices.
std::vector<int> goal_frames(const EmbeddedEpisode& demo, const LabelMethod& method,
                             const DecomposeParams& params, std::uint64_t seed);

}  // namespace uvd::policy
