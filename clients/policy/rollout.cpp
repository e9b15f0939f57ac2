#include "clients/policy/rollout.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "daemon/core/decompose.h"

namespace uvd::policy {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

void RolloutTally::add(const RolloutResult& r) {
  ++rollouts;
  successes += r.success ? 1 : 0;
  subtasks += static_cast<int>(r.completion.size());
  completed += r.completed;
}

double RolloutTally::success() const {
  return rollouts ? static_cast<double>(successes) / rollouts : 0.0;
}

double RolloutTally::completion() const {
  return subtasks ? static_cast<double>(completed) / subtasks : 0.0;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * (values.size() - 1))];
}

RelayGoals relay_goals(const Embeddings& demo_embeddings, const std::vector<int>& subgoals) {
  if (subgoals.empty()) throw std::invalid_argument("relay goals: no subgoals");
  RelayGoals goals;
  goals.subgoals.resize(static_cast<int>(subgoals.size()), demo_embeddings.cols());
  for (std::size_t k = 0; k < subgoals.size(); ++k) {
    if (subgoals[k] < 0 || subgoals[k] >= demo_embeddings.rows()) {
      throw std::invalid_argument("relay goals: subgoal frame " + std::to_string(subgoals[k]) +
                                  " is outside the demonstration's " +
                                  std::to_string(demo_embeddings.rows()) + " frames");
    }
    goals.subgoals.row(static_cast<int>(k)) = demo_embeddings.row(subgoals[k]);
  }
  goals.budgets = budgets(subgoals);
  return goals;
}

RolloutResult rollout_policy(sim::KitchenEnv& env, sim::Renderer& renderer,
                             encode::Encoder& encoder, Policy& policy, const RelayGoals& goals,
                             const RolloutSpec& spec) {
  if (spec.order.empty()) throw std::invalid_argument("rollout: empty task order");
  PolicyStep policy_step(encoder, policy);
  GoalRelay relay(goals.subgoals, goals.budgets, spec.relay);
  env.reset(spec.seed);
  RolloutResult result;
  const auto all_done = [&] {
    const auto done = env.completed();
    return std::all_of(spec.order.begin(), spec.order.end(),
                       [&](sim::Subtask s) { return done[sim::subtask_index(s)]; });
  };
  while (result.steps < spec.max_steps && !all_done()) {
    const cv::Mat frame = renderer.render(env.model(), env.data());
    const uvd::image_data_t image = wire_image(frame);
    const auto start = Clock::now();
    const Embedding observation = policy_step.embed(image);
    const RelayStep relayed = relay.observe(observation);
    result.goal_switches += relayed.switched ? 1 : 0;
    const StepAction step =
        policy_step.act(observation, env.proprio(), goals.subgoals, relayed.next_goal_index);
    result.policy_ms.push_back(step.policy_ms);
    result.step_ms.push_back(ms_since(start));
    result.actions.push_back(step.action);
    result.goal_indices.push_back(step.goal_index);
    env.step(sim::Action::from_array(step.action.data()));
    ++result.steps;
  }
  for (sim::Subtask s : spec.order) {
    const auto& c = env.completion_steps()[sim::subtask_index(s)];
    result.completion.push_back(c);
    result.completed += c ? 1 : 0;
  }
  result.success = result.completed == static_cast<int>(spec.order.size());
  return result;
}

}  // namespace uvd::policy
