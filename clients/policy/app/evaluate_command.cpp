/// @file `uvd-policy evaluate`: in-process rollouts of a trained policy in the kitchen, each
/// conditioned on one demonstration of a dataset (its subgoals, followed by goal relaying),
/// from initial states no demonstration started from (--start new) or from each
/// demonstration's own (--start demo, the authors' protocol). Prints success and completion.

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/rollout.h"
#include "clients/term/progress_bar.h"
#include "daemon/encode/encoder.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

nlohmann::json completion_steps(const RolloutResult& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& c : r.completion) steps.push_back(c ? nlohmann::json(*c) : nlohmann::json());
  return steps;
}

// What the robot did, step by step: the action, its subgoal, and (ground truth, for the reader)
// the end-effector position before it and whether a part was held.
nlohmann::json trace_json(const RolloutResult& r) {
  return {{"actions", r.actions},
          {"goal_index", r.goal_indices},
          {"ee_position", r.ee_positions},
          {"grasping", r.grasping}};
}

void run(const PolicyConfig& config) {
  require(config.model, "model");
  require(config.data, "data");
  const DecomposeParams decompose = decompose_params(config);
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  PolicyModel model = load_policy_model(config.model, *encoder);
  const LabelMethod goals =
      parse_label_method(config.goals.empty() ? model.card.labels : config.goals, "--goals");
  validate(decompose);
  const bool from_demo = config.start == "demo";
  if (from_demo && config.rollouts != 1) {
    throw std::invalid_argument(
        "--rollouts: must be 1 with --start demo (rollouts from one state are the same)");
  }
  const bool bars = !config.quiet && term::stderr_is_terminal();
  term::ProgressBar loading("embed", bars, "demos", "demos/s");
  std::vector<EmbeddedEpisode> demos = load_dataset(
      config.data, *encoder, [&](int done, int total) { loading.update(done, total); });
  loading.finish();
  const std::string subgoal_spec =
      config.subgoal_encoder.empty() ? model.card.subgoal_encoder : config.subgoal_encoder;
  if (!subgoal_spec.empty() && goals.kind == LabelKind::kUvd) {
    auto subgoal_encoder = encode::make_encoder(subgoal_spec);
    attach_subgoal_embeddings(demos, config.data, *subgoal_encoder);
  }

  // Demonstration i's rollouts start from seeds seed + i * rollouts, ... (or from its own seed);
  // its labels draw from the first.
  std::vector<ConditionedRollouts> items;
  std::uint64_t seed = config.seed;
  for (const EmbeddedEpisode& demo : demos) {
    ConditionedRollouts item;
    item.demo = &demo;
    item.subgoals = demo_subgoals(demo, goals, decompose, seed);
    try {
      item.order = sim::parse_task_order(demo.order_text());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          "--data: " + demo.folder + ": meta.json task_order '" + demo.order_text() + "': " +
          e.what() + "; evaluate rolls out in the kitchen, so it needs orders of its subtasks");
    }
    if (demo.width <= 0 || demo.height <= 0) {
      throw std::invalid_argument("--data: " + demo.folder +
                                  ": the camera image size is unknown (embeddings only): add "
                                  "the frames, or meta.json image {\"width\", \"height\"}");
    }
    for (int k = 0; k < config.rollouts; ++k) {
      item.seeds.push_back(from_demo ? demo.seed : seed);
      ++seed;
    }
    items.push_back(std::move(item));
  }
  std::map<std::string, RolloutTally> by_order;
  RolloutTally all;
  std::vector<double> policy_ms, step_ms;
  nlohmann::json runs = nlohmann::json::array();
  term::ProgressBar progress("evaluate", bars, "rollouts", "rollouts/s");
  const int total = static_cast<int>(demos.size()) * config.rollouts;
  evaluate_rollouts(*encoder, model.policy, items, config.max_steps, relay_params(config),
                    [&](std::size_t i, std::uint64_t rollout_seed, const RolloutResult& r) {
                      const EmbeddedEpisode& demo = *items[i].demo;
                      by_order[demo.order_text()].add(r);
                      all.add(r);
                      policy_ms.insert(policy_ms.end(), r.policy_ms.begin(), r.policy_ms.end());
                      step_ms.insert(step_ms.end(), r.step_ms.begin(), r.step_ms.end());
                      runs.push_back({{"demo", demo.folder},
                                      {"task_order", demo.order_text()},
                                      {"seed", rollout_seed},
                                      {"subgoals", items[i].subgoals},
                                      {"steps", r.steps},
                                      {"completed", r.completed},
                                      {"success", r.success},
                                      {"goal_switches", r.goal_switches},
                                      {"completion_steps", completion_steps(r)},
                                      {"trace", trace_json(r)}});
                      progress.update(all.rollouts, total);
                    });
  progress.finish();

  std::printf(
      "evaluate: model %s (labels %s), goals %s, %d rollouts from %s, max %d steps, %d "
      "threads\n",
      config.model.c_str(), model.card.labels.c_str(), goals.name().c_str(), all.rollouts,
      from_demo ? "the demos' own initial states" : "new initial states", config.max_steps,
      threads);
  std::printf("  %-48s %8s %8s %10s\n", "task order", "rollouts", "success", "completion");
  for (const auto& [order, t] : by_order) {
    std::printf("  %-48s %8d %8.3f %10.3f\n", order.c_str(), t.rollouts, t.success(),
                t.completion());
  }
  std::printf("  %-48s %8d %8.3f %10.3f\n", "all", all.rollouts, all.success(), all.completion());
  std::printf(
      "  per action: policy forward p50 %.2f ms, p99 %.2f ms; embed + relay + policy p50 "
      "%.2f ms, p99 %.2f ms\n",
      percentile(policy_ms, 0.5), percentile(policy_ms, 0.99), percentile(step_ms, 0.5),
      percentile(step_ms, 0.99));
  if (!config.json.empty()) {
    const nlohmann::json j = {{"model", config.model},
                              {"labels", model.card.labels},
                              {"goals", goals.name()},
                              {"start", config.start},
                              {"encoder", encoder->name()},
                              {"success", all.success()},
                              {"completion", all.completion()},
                              {"rollouts", all.rollouts},
                              {"policy_ms_p50", percentile(policy_ms, 0.5)},
                              {"policy_ms_p99", percentile(policy_ms, 0.99)},
                              {"step_ms_p50", percentile(step_ms, 0.5)},
                              {"step_ms_p99", percentile(step_ms, 0.99)},
                              {"runs", runs}};
    std::ofstream out(config.json);
    out << j.dump(2) << "\n";
    if (!out) throw std::invalid_argument("--json: cannot write '" + config.json + "'");
  }
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  add_policy_command(
      app, "evaluate",
      "Roll the policy out in the kitchen (in-process), conditioned on each demo of a dataset",
      run);
}

}  // namespace uvd::policy
