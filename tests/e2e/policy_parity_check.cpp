/// @file The in-process evaluator against the bus: runs rollout_policy with the model, seed and
/// task subgoals (fetched from the running uvdd, as `uvd-policy run` gets them) of a finished
/// `uvd-sim rollout --report`, and checks that it took the same actions (within 1e-4), was
/// conditioned on the same subgoals and completed the same subtasks at the same steps as the
/// policy process did on the bus. Exit 0 if so, 1 (with the first difference) if not.
/// Usage: policy_parity_check LCM_URL MODEL_DIR TASK_ID ROLLOUT_JSON

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/lib/uvd_client.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/policy_process.h"
#include "clients/policy/rollout.h"
#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"
#include "sim/subtask.h"

namespace {

constexpr double kTolerance = 1e-4;

int check(int argc, char** argv) {
  using namespace uvd;
  if (argc != 5) {
    std::cerr << "usage: policy_parity_check LCM_URL MODEL_DIR TASK_ID ROLLOUT_JSON\n";
    return 2;
  }
  const std::string url = argv[1], model_dir = argv[2], task = argv[3];
  std::ifstream in(argv[4]);
  const nlohmann::json bus_run = nlohmann::json::parse(in);
  const nlohmann::json& trace = bus_run.at("trace");

  auto encoder = encode::make_encoder("pixel");
  policy::PolicyModel model = policy::load_policy_model(model_dir, *encoder);
  auto bus = bus::make_lcm_bus(url);
  client::Client client(*bus);
  const policy::RelayGoals goals =
      policy::task_goals(client.fetch_task_subgoals(task), model.card.encoder_fingerprint);

  policy::RolloutSpec spec;
  spec.order = sim::parse_task_order(bus_run.at("task_order").get<std::string>());
  spec.seed = bus_run.at("seed").get<std::uint64_t>();
  spec.max_steps = static_cast<int>(trace.size());
  sim::KitchenEnv env;
  sim::Renderer renderer(env.model(), bus_run.at("width").get<int>(),
                         bus_run.at("height").get<int>());
  const policy::RolloutResult local =
      policy::rollout_policy(env, renderer, *encoder, model.policy, goals, spec);

  double worst = 0;
  for (int t = 0; t < local.steps; ++t) {
    const nlohmann::json& step = trace.at(t);
    if (step.at("action").is_null()) {
      std::printf("parity: step %d: the bus rollout got no action (timeout)\n", t);
      return 1;
    }
    for (int i = 0; i < sim::Action::kSize; ++i) {
      const double diff = std::abs(step.at("action").at(i).get<double>() - local.actions[t][i]);
      worst = std::max(worst, diff);
      if (diff > kTolerance) {
        std::printf("parity: step %d action[%d]: bus %.6f, in-process %.6f\n", t, i,
                    step.at("action").at(i).get<double>(), local.actions[t][i]);
        return 1;
      }
    }
    if (step.at("policy_goal_index").get<int>() != local.goal_indices[t]) {
      std::printf("parity: step %d: bus conditioned on subgoal %d, in-process on %d\n", t,
                  step.at("policy_goal_index").get<int>(), local.goal_indices[t]);
      return 1;
    }
  }
  const nlohmann::json& completions = bus_run.at("ground_truth_completions");
  for (std::size_t k = 0; k < spec.order.size(); ++k) {
    const std::string name = sim::subtask_name(spec.order[k]);
    const bool bus_done = completions.contains(name);
    const auto& mine = local.completion[k];
    if (bus_done != mine.has_value() || (mine && completions.at(name).get<int>() != *mine)) {
      std::printf("parity: %s completed on the bus at %s, in-process at %s\n", name.c_str(),
                  bus_done ? completions.at(name).dump().c_str() : "never",
                  mine ? std::to_string(*mine).c_str() : "never");
      return 1;
    }
  }
  if (local.completed != bus_run.at("completed").get<int>()) {
    std::printf("parity: completed %d on the bus, %d in-process\n",
                bus_run.at("completed").get<int>(), local.completed);
    return 1;
  }
  std::printf(
      "parity: %d steps, same actions (largest difference %.2g) and subgoals, %d/%zu subtasks "
      "completed on both paths\n",
      local.steps, worst, local.completed, spec.order.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return check(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "policy_parity_check: error: " << e.what() << "\n";
    return 2;
  }
}
