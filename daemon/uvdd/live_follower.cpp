/// @file LiveFollower.

#include "daemon/uvdd/live_follower.h"

#include "daemon/core/distance.h"
#include "uvd/control_t.hpp"

namespace uvd::uvdd {
namespace {

RelayParams relay_for(RelayParams relay, std::int8_t goal_mode) {
  relay.mode =
      goal_mode == uvd::control_t::GOAL_MODE_BUDGETED ? RelayMode::kBudgeted : RelayMode::kDistance;
  return relay;
}

RewardParams reward_for(RewardParams reward, std::int8_t reward_mode) {
  reward.final_goal_only = reward_mode == uvd::control_t::REWARD_MODE_FINAL_GOAL;
  return reward;
}

}  // namespace

LiveFollower::LiveFollower(FollowSpec spec, RelayParams relay, RewardParams reward)
    : spec_(std::move(spec)),
      epsilon_(relay.epsilon),
      relay_(spec_.subgoals,
             spec_.budgets.empty() ? std::vector<int>(spec_.subgoals.rows(), 0) : spec_.budgets,
             relay_for(relay, spec_.goal_mode)),
      shaper_(spec_.subgoals, reward_for(reward, spec_.reward_mode)) {
  if (spec_.goal_mode == uvd::control_t::GOAL_MODE_NEAREST)
    nearest_.emplace(spec_.task->frames, spec_.task->labels);
}

void LiveFollower::reset() {
  relay_.reset();
  shaper_.reset();
}

uvd::goal_t LiveFollower::step(const std::string& episode,
                               const Eigen::Ref<const Embedding>& observation) {
  if (!episode_ || *episode_ != episode) {
    if (episode_) reset();
    episode_ = episode;
  }
  uvd::goal_t out{};
  out.task_id = spec_.task_id;
  out.goal_mode = spec_.goal_mode;
  out.reward_mode = spec_.reward_mode;
  out.num_goals = static_cast<int>(spec_.subgoals.rows());
  out.nearest_frame = -1;
  if (nearest_) {
    const NearestFrame nearest = nearest_->query_one(observation);
    out.goal_index = nearest.subgoal;
    out.next_goal_index = nearest.subgoal;
    out.nearest_frame = spec_.task->record.frame_indices[nearest.frame];
    out.steps_on_goal = 0;
    out.distance = distance(observation.data(), spec_.subgoals.row(nearest.subgoal).data(),
                            static_cast<int>(observation.size()));
    out.switched = false;
    out.forced = false;
  } else {
    const RelayStep step = relay_.observe(observation);
    out.goal_index = step.goal_index;
    out.next_goal_index = step.next_goal_index;
    out.steps_on_goal = step.steps_on_goal;
    out.distance = step.distance;
    out.normalized_distance = step.normalized_distance;
    out.switched = step.switched;
    out.forced = step.forced;
    out.done = step.done;
  }
  const RewardTerms terms = shaper_.step(observation, out.goal_index);
  if (nearest_) {
    out.normalized_distance = terms.normalized_distance;
    out.done = out.goal_index == out.num_goals - 1 && terms.final_normalized_distance < epsilon_;
  }
  out.goal_frame = spec_.goal_frames[out.goal_index];
  out.next_goal_frame =
      out.next_goal_index < out.num_goals ? spec_.goal_frames[out.next_goal_index] : -1;
  out.reward.progress = terms.progress;
  out.reward.subgoal_bonus = terms.subgoal_bonus;
  out.reward.final_bonus = terms.final_bonus;
  out.reward.total = terms.total;
  out.reward.normalized_distance = terms.normalized_distance;
  out.reward.final_normalized_distance = terms.final_normalized_distance;
  return out;
}

}  // namespace uvd::uvdd
