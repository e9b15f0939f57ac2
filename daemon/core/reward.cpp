/// @file UVD reward: clipped normalised progress plus subgoal and final-goal bonuses.

#include "daemon/core/reward.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "daemon/core/distance.h"

namespace uvd {

RewardShaper::RewardShaper(Embeddings subgoals, RewardParams params)
    : subgoals_(std::move(subgoals)), params_(params) {
  if (subgoals_.rows() == 0) throw std::invalid_argument("subgoals: at least one is needed");
  if (!(params_.epsilon > 0.0)) throw std::invalid_argument("epsilon: must be > 0");
  if (params_.final_goal_only) {
    // The baseline conditions on g_m alone and gives no subgoal bonus.
    subgoals_ = Embeddings(subgoals_.bottomRows(1));
    params_.beta = 0.0;
  }
  const int count = static_cast<int>(subgoals_.rows());
  const int dim = static_cast<int>(subgoals_.cols());
  divisors_ = Eigen::VectorXd::Ones(count);
  for (int i = 1; i < count; ++i) {
    divisors_[i] = distance(subgoals_.row(i - 1).data(), subgoals_.row(i).data(), dim);
  }
}

double RewardShaper::normalized(const Eigen::Ref<const Embedding>& observation,
                                int goal_index) const {
  const double d = distance(observation.data(), subgoals_.row(goal_index).data(),
                            static_cast<int>(subgoals_.cols()));
  const double divisor = divisors_[goal_index];
  return divisor > 0.0 ? d / divisor : d;
}

RewardTerms RewardShaper::step(const Eigen::Ref<const Embedding>& observation, int goal_index) {
  if (observation.size() != subgoals_.cols()) {
    throw std::invalid_argument("observation: dimension " + std::to_string(observation.size()) +
                                " does not match the subgoals' " +
                                std::to_string(subgoals_.cols()));
  }
  if (goal_index < 0) throw std::invalid_argument("goal_index: must be >= 0");
  const int last = static_cast<int>(subgoals_.rows()) - 1;
  const int goal = params_.final_goal_only ? 0 : std::min(goal_index, last);
  if (!previous_) {
    divisors_[0] =
        distance(observation.data(), subgoals_.row(0).data(), static_cast<int>(subgoals_.cols()));
  }

  RewardTerms terms;
  terms.normalized_distance = normalized(observation, goal);
  terms.final_normalized_distance = normalized(observation, last);
  if (previous_) {
    const double progress = normalized(*previous_, goal) - terms.normalized_distance;
    terms.progress = params_.alpha * std::clamp(progress, -1.0, 1.0);
  }
  terms.subgoal_bonus = terms.normalized_distance < params_.epsilon ? params_.beta : 0.0;
  terms.final_bonus = terms.final_normalized_distance < params_.epsilon ? params_.gamma : 0.0;
  terms.total = terms.progress + terms.subgoal_bonus + terms.final_bonus;
  previous_ = observation;
  return terms;
}

void RewardShaper::reset() {
  previous_.reset();
  divisors_[0] = 1.0;
}

}  // namespace uvd
