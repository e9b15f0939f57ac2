#pragma once
/// @file Decomposition quality against ground-truth subtask completion.

#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/encode/encoder.h"
#include "sim/episode.h"

namespace uvd::sim {

/// Hits of one subgoal selection on one episode.
struct SubgoalScore {
  int ground_truth = 0;  ///< Completion frames in the episode.
  int hits = 0;          ///< Completion frames with a subgoal within the tolerance.
  int subgoals = 0;      ///< Subgoals selected.
  int precise = 0;       ///< Subgoals within the tolerance of some completion frame.

  /// Adds another episode's counts.
  SubgoalScore& operator+=(const SubgoalScore& other);
  /// hits / ground_truth (0 if no ground truth).
  double recall() const;
  /// precise / subgoals (0 if no subgoals).
  double precision() const;
  /// subgoals / ground_truth (0 if no ground truth).
  double subgoals_per_subtask() const;
};

/// Counts the completion frames of `ground_truth` that have a subgoal within +-`tolerance`
/// frames, and the subgoals that have a completion frame within +-`tolerance`.
SubgoalScore score_subgoals(const std::vector<int>& subgoals, const std::vector<int>& ground_truth,
                            int tolerance);

}  // namespace uvd::sim

namespace uvd::sim {

/// One episode decomposed by UVD and by the baselines (same subgoal count).
struct EpisodeQuality {
  std::vector<int> ground_truth;  ///< Completion frames.
  std::vector<int> uvd;           ///< UVD subgoals.
  std::vector<int> equal;         ///< Equally spaced, as many as UVD found.
  std::vector<int> random;        ///< Random (seeded by the episode seed), as many.
  SubgoalScore uvd_score;         ///< Scores of each selection.
  SubgoalScore equal_score;       ///< ...
  SubgoalScore random_score;      ///< ...
};

/// Embeds the episode's frames with `encoder`, decomposes, scores against ground truth.
EpisodeQuality evaluate_episode(const Episode& episode, encode::Encoder& encoder,
                                const DecomposeParams& params, int tolerance);

}  // namespace uvd::sim
