#pragma once
/// @file Where the environments of reinforcement learning get their rewards and goals: the UVD
/// reward (daemon/core/reward.h) and the distance goal relay (daemon/core/goal_relay.h) computed
/// in process, as uvdd computes them for a live stream following a task, or (rl_bus_rewards.h)
/// uvdd's own answers over the bus.

#include <memory>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"
#include "daemon/core/reward.h"
#include "uvd/image_data_t.hpp"

namespace uvd::policy {

/// One environment's new observation.
struct EnvObservation {
  int env = 0;                               ///< Environment index.
  std::string episode;                       ///< Episode id, unique within the run.
  int frame = 0;                             ///< Index in the episode (0: after its reset).
  const uvd::image_data_t* image = nullptr;  ///< The frame as sent on the wire (JPEG).
};

/// The reward of one observation and the goal that follows.
struct EnvReward {
  double reward = 0;  ///< Eq. 8, unscaled.
  int goal = 0;       ///< Subgoal the observation was rewarded against.
  int next_goal = 0;  ///< Subgoal to condition on from now (the last one stays).
};

/// Rewards a batch of observations; a frame 0 starts its environment's episode over.
class EnvRewards {
 public:
  virtual ~EnvRewards() = default;
  /// `embeddings` row k is the encoder's embedding of observations[k]'s image after the JPEG
  /// round trip. Returns one reward per observation, in order.
  virtual std::vector<EnvReward> observe(const std::vector<EnvObservation>& observations,
                                         const Embeddings& embeddings) = 0;
};

/// In process: per environment a distance relay (epsilon = params.epsilon) over `subgoals` and
/// a RewardShaper, the pair uvdd's live follower runs for the goal mode `distance`.
std::unique_ptr<EnvRewards> make_in_process_rewards(int envs, const Embeddings& subgoals,
                                                    const RewardParams& params);

}  // namespace uvd::policy
