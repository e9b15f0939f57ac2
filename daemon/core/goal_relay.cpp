/// @file Goal relay: distance threshold, optionally held to the subgoal budgets.

#include "daemon/core/goal_relay.h"

#include <stdexcept>
#include <string>

#include "daemon/core/distance.h"

namespace uvd {

GoalRelay::GoalRelay(Embeddings subgoals, std::vector<int> budgets, RelayParams params)
    : subgoals_(std::move(subgoals)), budgets_(std::move(budgets)), params_(params) {
  if (subgoals_.rows() == 0) throw std::invalid_argument("subgoals: at least one is needed");
  if (params_.mode == RelayMode::kBudgeted &&
      budgets_.size() != static_cast<std::size_t>(subgoals_.rows())) {
    throw std::invalid_argument("budgets: expected " + std::to_string(subgoals_.rows()) +
                                " entries, got " + std::to_string(budgets_.size()));
  }
  if (!(params_.epsilon > 0.0)) throw std::invalid_argument("epsilon: must be > 0");
  if (params_.delta < 0) throw std::invalid_argument("delta: must be >= 0");
}

RelayStep GoalRelay::observe(const Eigen::Ref<const Embedding>& observation) {
  if (observation.size() != subgoals_.cols()) {
    throw std::invalid_argument("observation: dimension " + std::to_string(observation.size()) +
                                " does not match the subgoals' " +
                                std::to_string(subgoals_.cols()));
  }
  RelayStep step;
  step.num_goals = num_goals();
  if (done()) {
    step.goal_index = num_goals() - 1;
    step.next_goal_index = num_goals();
    step.done = true;
    step.distance = distance(observation.data(), subgoals_.row(step.goal_index).data(),
                             static_cast<int>(subgoals_.cols()));
    step.normalized_distance =
        reference_distance_ > 0 ? step.distance / reference_distance_ : step.distance;
    return step;
  }

  step.goal_index = current_;
  step.distance = distance(observation.data(), subgoals_.row(current_).data(),
                           static_cast<int>(subgoals_.cols()));
  if (++steps_on_goal_ == 1) reference_distance_ = step.distance;
  // A zero reference (the first observation already on the goal) counts as 1.
  step.normalized_distance =
      reference_distance_ > 0 ? step.distance / reference_distance_ : step.distance;
  step.steps_on_goal = steps_on_goal_;

  bool reached = step.normalized_distance < params_.epsilon;
  if (params_.mode == RelayMode::kBudgeted) {
    const int budget = budgets_[current_];
    if (reached && steps_on_goal_ < budget - params_.delta) reached = false;  // too early
    step.forced = !reached && steps_on_goal_ > budget + params_.delta;
  }
  step.switched = reached || step.forced;
  if (step.switched) {
    ++current_;
    steps_on_goal_ = 0;
  }
  step.next_goal_index = current_;
  step.done = done();
  return step;
}

void GoalRelay::reset() {
  current_ = 0;
  steps_on_goal_ = 0;
  reference_distance_ = 0.0;
}

}  // namespace uvd
