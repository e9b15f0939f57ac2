#pragma once
/// @file Channel names of the simulator's own messages (next to uvdd's, same prefix).

#include <string>

namespace uvd::sim {

/// The simulator's channels for one uvdd prefix.
struct SimChannels {
  std::string observation;  ///< out: uvd.sim_observation_t, one per rollout control step
  std::string action;       ///< in: uvd.sim_action_t, one per observation, from the policy

  /// The channels for `prefix`.
  explicit SimChannels(const std::string& prefix)
      : observation(prefix + "SIM_OBS"), action(prefix + "SIM_ACTION") {}
};

}  // namespace uvd::sim
