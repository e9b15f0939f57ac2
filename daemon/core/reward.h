#pragma once
/// @file UVD reward shaping (Appendix A, Eq. 8).

#include <optional>

#include "daemon/core/embeddings.h"

namespace uvd {

/// Weights of the reward terms.
struct RewardParams {
  double alpha = 5.0;            ///< Weight of the clipped progress term.
  double beta = 3.0;             ///< Bonus for reaching the current subgoal.
  double gamma = 6.0;            ///< Bonus for reaching the final subgoal.
  double epsilon = 0.2;          ///< Normalised distance under which a goal counts as reached.
  bool final_goal_only = false;  ///< Baseline: condition on g_m alone, beta = 0.
};

/// One step's reward, term by term.
struct RewardTerms {
  double progress = 0.0;             ///< alpha * clip(dn(o_{t-1}; g_i) - dn(o_t; g_i), -1, 1).
  double subgoal_bonus = 0.0;        ///< beta * [dn(o_t; g_i) < eps].
  double final_bonus = 0.0;          ///< gamma * [dn(o_t; g_m) < eps].
  double total = 0.0;                ///< Sum of the three.
  double normalized_distance = 0.0;  ///< dn(o_t; g_i).
  double final_normalized_distance = 0.0;  ///< dn(o_t; g_m).
};

/// Computes rewards along one episode. dn(o; g_i) = d(o; g_i) / d(g_{i-1}; g_i); for i = 0 the
/// divisor is the distance of the episode's first observation to g_0. A zero divisor counts as 1.
class RewardShaper {
 public:
  /// `subgoals` is K x D (K >= 1), chronological.
  RewardShaper(Embeddings subgoals, RewardParams params);

  /// Reward for observation o_t while following subgoal `goal_index` (ignored for the baseline).
  /// The progress term is 0 on the first observation of an episode.
  RewardTerms step(const Eigen::Ref<const Embedding>& observation, int goal_index);
  /// Starts a new episode.
  void reset();

 private:
  double normalized(const Eigen::Ref<const Embedding>& observation, int goal_index) const;

  Embeddings subgoals_;
  RewardParams params_;
  Eigen::VectorXd divisors_;  // d(g_{i-1}; g_i); entry 0 set from the first observation
  std::optional<Embedding> previous_;
};

}  // namespace uvd
