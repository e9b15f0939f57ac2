#include "clients/policy/rl_rewards.h"

#include <algorithm>
#include <stdexcept>

#include "daemon/core/goal_relay.h"

namespace uvd::policy {
namespace {

class InProcessRewards : public EnvRewards {
 public:
  InProcessRewards(int envs, const Embeddings& subgoals, const RewardParams& params) {
    if (envs < 1) throw std::invalid_argument("envs: must be >= 1");
    RelayParams relay;
    relay.mode = RelayMode::kDistance;
    relay.epsilon = params.epsilon;
    const std::vector<int> no_budgets(static_cast<std::size_t>(subgoals.rows()), 0);
    for (int i = 0; i < envs; ++i)
      followers_.push_back({{subgoals, no_budgets, relay}, {subgoals, params}});
    last_goal_ = static_cast<int>(subgoals.rows()) - 1;
  }

  std::vector<EnvReward> observe(const std::vector<EnvObservation>& observations,
                                 const Embeddings& embeddings) override {
    if (embeddings.rows() != static_cast<Eigen::Index>(observations.size()))
      throw std::invalid_argument("embeddings: one row per observation is needed");
    std::vector<EnvReward> out(observations.size());
    for (std::size_t k = 0; k < observations.size(); ++k) {
      Follower& f = followers_.at(static_cast<std::size_t>(observations[k].env));
      if (observations[k].frame == 0) {
        f.relay.reset();
        f.shaper.reset();
      }
      const auto embedding = embeddings.row(static_cast<Eigen::Index>(k)).transpose();
      const RelayStep step = f.relay.observe(embedding);
      out[k].reward = f.shaper.step(embedding, step.goal_index).total;
      out[k].goal = step.goal_index;
      out[k].next_goal = std::min(step.next_goal_index, last_goal_);
    }
    return out;
  }

 private:
  struct Follower {
    GoalRelay relay;
    RewardShaper shaper;
  };
  std::vector<Follower> followers_;
  int last_goal_ = 0;
};

}  // namespace

std::unique_ptr<EnvRewards> make_in_process_rewards(int envs, const Embeddings& subgoals,
                                                    const RewardParams& params) {
  return std::make_unique<InProcessRewards>(envs, subgoals, params);
}

}  // namespace uvd::policy
