#include "clients/policy/rollout.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "daemon/bus/bus.h"
#include "daemon/core/decompose.h"
#include "proto_lcm/image_codec.h"

namespace uvd::policy {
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
    const uvd::image_data_t image = proto::wire_image(frame);
    const std::int64_t start = bus::steady_ns();
    const Embedding observation = policy_step.embed(image);
    const RelayStep relayed = relay.observe(observation);
    result.goal_switches += relayed.switched ? 1 : 0;
    const StepAction step =
        policy_step.act(observation, env.proprio(), goals.subgoals, relayed.next_goal_index);
    result.policy_ms.push_back(step.policy_ms);
    result.step_ms.push_back(bus::ms_since(start));
    result.actions.push_back(step.action);
    result.goal_indices.push_back(step.goal_index);
    const Eigen::Vector3d ee = env.ee_position();
    result.ee_positions.push_back({ee.x(), ee.y(), ee.z()});
    result.grasping.push_back(env.grasped().has_value());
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

void evaluate_rollouts(encode::Encoder& encoder, Policy& policy,
                       const std::vector<ConditionedRollouts>& items, int max_steps,
                       const RelayParams& relay, const RolloutDone& done) {
  if (items.empty()) throw std::invalid_argument("evaluate: no rollouts to run");
  for (const ConditionedRollouts& item : items) {
    if (!item.demo) throw std::invalid_argument("evaluate: a rollout has no conditioning demo");
    if (item.demo->width != items.front().demo->width ||
        item.demo->height != items.front().demo->height) {
      throw std::invalid_argument(item.demo->folder + ": image size differs from the first demo's");
    }
  }
  sim::KitchenEnv env;
  sim::Renderer renderer(env.model(), items.front().demo->width, items.front().demo->height);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const ConditionedRollouts& item = items[i];
    const RelayGoals goals = relay_goals(item.demo->embeddings, item.subgoals);
    for (const std::uint64_t seed : item.seeds) {
      RolloutSpec spec;
      spec.order = item.order;
      spec.seed = seed;
      spec.max_steps = max_steps;
      spec.relay = relay;
      const RolloutResult r = rollout_policy(env, renderer, encoder, policy, goals, spec);
      if (done) done(i, seed, r);
    }
  }
}

}  // namespace uvd::policy
