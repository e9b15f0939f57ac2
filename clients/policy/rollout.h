#pragma once
/// @file In-process evaluation building block: the learned policy drives the kitchen, following a
/// demonstration's subgoals by goal relaying. The policy sees only what it sees on the bus (the
/// camera frame through the wire codec, embedded; the proprioception; the goal embedding) and
/// runs the same PolicyStep as `uvd-policy run`; completion is read by the evaluator only.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "clients/policy/demo_dataset.h"
#include "clients/policy/policy.h"
#include "clients/policy/policy_step.h"
#include "daemon/core/goal_relay.h"
#include "daemon/encode/encoder.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::policy {

/// The subgoal frames `subgoals` of a demonstration with embeddings `demo_embeddings`.
/// Throws std::invalid_argument for an empty list or a frame out of range.
RelayGoals relay_goals(const Embeddings& demo_embeddings, const std::vector<int>& subgoals);

/// One rollout.
struct RolloutSpec {
  std::vector<sim::Subtask> order;  ///< Subtasks that must complete (evaluation only).
  std::uint64_t seed = 0;           ///< Initial state of the kitchen.
  int max_steps = 600;              ///< Step limit.
  RelayParams relay;                ///< Goal relay settings (default: uvdd's defaults).
};

/// What happened.
struct RolloutResult {
  int steps = 0;                               ///< Control steps taken.
  std::vector<std::optional<int>> completion;  ///< Per subtask of the order, step it held.
  int completed = 0;                           ///< Subtasks of the order completed.
  bool success = false;                        ///< All of them.
  int goal_switches = 0;                       ///< Relay switches to the next subgoal.
  std::vector<ActionValues> actions;           ///< The action taken at each step.
  std::vector<int> goal_indices;               ///< The subgoal each action was conditioned on.
  /// Ground truth for the report, evaluation only: the end-effector position before each action
  /// and whether a part was held then.
  std::vector<std::array<double, 3>> ee_positions;
  std::vector<bool> grasping;
  std::vector<double> policy_ms;  ///< Policy forward pass time per action.
  std::vector<double> step_ms;    ///< Embedding + relay + policy per action (no physics/render).
};

/// Success and completion over rollouts.
struct RolloutTally {
  int rollouts = 0;   ///< Rollouts counted.
  int successes = 0;  ///< Of those, rollouts that completed every subtask.
  int subtasks = 0;   ///< Subtasks asked for, summed over rollouts.
  int completed = 0;  ///< Of those, subtasks completed.

  void add(const RolloutResult& r);
  /// successes / rollouts (0 without rollouts).
  double success() const;
  /// completed / subtasks (0 without subtasks).
  double completion() const;
};

/// Resets `env` with the spec's seed and runs the policy until every subtask of the order is
/// complete or the step limit is reached. Each step, as on the bus: render, JPEG round trip
/// (proto::wire_image, decode), embed with `encoder`, relay (as uvdd does for the live frame), the
/// policy on (embedding, proprioception, subgoal conditioning_goal(next goal)), env.step.
/// Throws std::invalid_argument if the policy does not fit `encoder` or the kitchen.
RolloutResult rollout_policy(sim::KitchenEnv& env, sim::Renderer& renderer,
                             encode::Encoder& encoder, Policy& policy, const RelayGoals& goals,
                             const RolloutSpec& spec);

/// Rollouts conditioned on one demonstration: its subgoals, the task order to complete and one
/// initial state (seed) per rollout.
struct ConditionedRollouts {
  const EmbeddedEpisode* demo = nullptr;  ///< The conditioning demonstration (its embeddings).
  std::vector<int> subgoals;              ///< Its subgoal frames (demo_subgoals).
  std::vector<sim::Subtask> order;        ///< What each rollout must complete.
  std::vector<std::uint64_t> seeds;       ///< One rollout per seed, in this order.
};

/// Called after each rollout with the index of its ConditionedRollouts, its seed and result.
using RolloutDone =
    std::function<void(std::size_t item, std::uint64_t seed, const RolloutResult& result)>;

/// The evaluation loop of `uvd-policy evaluate` and of the table: in a kitchen and renderer of
/// its own (the demonstrations' image size), every rollout of every item in turn
/// (rollout_policy with the item's relay_goals, `max_steps` and `relay`), each reported to
/// `done`. Throws std::invalid_argument for no items, an item without a demo, or demos of
/// different image sizes (naming the demo).
void evaluate_rollouts(encode::Encoder& encoder, Policy& policy,
                       const std::vector<ConditionedRollouts>& items, int max_steps,
                       const RelayParams& relay, const RolloutDone& done);

}  // namespace uvd::policy
