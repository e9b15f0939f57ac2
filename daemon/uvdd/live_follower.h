#pragma once
/// @file A live stream following a task: goal relay or nearest-neighbour goals, and rewards.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/goal_relay.h"
#include "daemon/core/retrieval.h"
#include "daemon/core/reward.h"
#include "daemon/uvdd/task_store.h"
#include "uvd/goal_t.hpp"

namespace uvd::uvdd {

/// What a live stream follows.
struct FollowSpec {
  std::string task_id;                     ///< Stored task id, empty for inline subgoals.
  std::string encoder;                     ///< Fingerprint of the subgoal embeddings.
  std::shared_ptr<const StoredTask> task;  ///< The stored task (null for inline subgoals).
  Embeddings subgoals;                     ///< K x D subgoal embeddings.
  std::vector<int> budgets;                ///< Budgets (stored tasks only).
  std::vector<int> goal_frames;            ///< Demo frame index of each subgoal (or -1).
  std::int8_t goal_mode = 0;               ///< control_t::GOAL_MODE_{BUDGETED,DISTANCE,NEAREST}.
  std::int8_t reward_mode = 0;             ///< control_t::REWARD_MODE_{UVD,FINAL_GOAL}.
};

/// Turns live embeddings into goal_t messages (goal, distances, reward terms).
class LiveFollower {
 public:
  /// Follows `spec`; relay and reward parameters come from the daemon's config.
  LiveFollower(FollowSpec spec, RelayParams relay, RewardParams reward);

  /// Evaluates one observation of `episode`; a new episode restarts the relay and rewards.
  /// Fills every goal and reward field of the result (not the stream/frame/time fields).
  uvd::goal_t step(const std::string& episode, const Eigen::Ref<const Embedding>& observation);
  /// Starts over at the first subgoal.
  void reset();

  /// What is followed.
  const FollowSpec& spec() const { return spec_; }

 private:
  FollowSpec spec_;
  double epsilon_;
  GoalRelay relay_;
  RewardShaper shaper_;
  std::optional<NearestGoalIndex> nearest_;
  std::optional<std::string> episode_;
};

}  // namespace uvd::uvdd
