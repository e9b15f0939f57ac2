#pragma once
/// @file Rewards over the bus: each environment's frames go to uvdd as a live stream following
/// the task demo, and uvdd's goal_t answers give the reward (reward_t.total) and the goal.

#include <chrono>
#include <memory>
#include <string>

#include "clients/policy/rl_rewards.h"
#include "clients/policy/rl_task.h"

namespace uvd::policy {

/// Where uvdd is and how the environments' streams are named.
struct BusRewardsSpec {
  std::string lcm_url;                      ///< LCM URL (ttl=0 on one host).
  std::string prefix;                       ///< uvdd's channel prefix.
  std::string stream;                       ///< Environment i streams as STREAM-i.
  int envs = 0;                             ///< Environments.
  bool final_goal_only = false;             ///< The final-goal baseline's reward mode.
  std::chrono::milliseconds timeout{3000};  ///< Wait this long for each answer.
};

/// Waits for uvdd, stores `task` in it as a demo of its wire frames (task id "rl-" and a hash of
/// those frames and the encoder fingerprint; a task of that id already stored is used as it
/// is), checks that uvdd's encoder is `encoder_fingerprint` and that its subgoal frames are
/// task.subgoals, and makes every environment's stream follow it (goal mode distance, the
/// reward mode of the spec). observe() sends each observation's wire image as a live frame
/// (episode and frame index as given) and waits for its goal. Throws std::runtime_error naming
/// what differs or did not answer.
std::unique_ptr<EnvRewards> make_bus_rewards(const BusRewardsSpec& spec, const TaskDemo& task,
                                             const std::string& encoder_fingerprint);

}  // namespace uvd::policy
