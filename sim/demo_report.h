#pragma once
/// @file Report figures of the main-job demo: the recorded demo's distance curves and its
/// subgoals next to the ground-truth completion frames; a rollout's reward trace.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/episode.h"

namespace uvd::sim {

/// Files written by write_demo_report().
struct DemoReportFiles {
  std::string curves_png;        ///< Distance curves of every decomposition iteration.
  std::string subgoals_png;      ///< The subgoal contact sheet.
  std::string comparison_png;    ///< Subgoals (top) next to ground-truth completions (bottom).
  bool offline_matches = false;  ///< Offline decomposition (pixel encoder) gave `subgoals`.
};

/// Embeds the demo with the pixel encoder, and writes curves.png, subgoals.png, report.json
/// and subgoals_vs_ground_truth.png into `dir` for the daemon's `subgoals`.
DemoReportFiles write_demo_report(const Episode& demo, const std::vector<int>& subgoals,
                                  const std::string& dir);

/// One rollout step as logged by `uvd-sim rollout`.
struct RolloutStep {
  int step = 0;                        ///< Control step.
  std::optional<int> goal_index;       ///< Subgoal evaluated (none if the goal timed out).
  std::optional<int> next_goal_index;  ///< Subgoal to follow next.
  double reward = 0.0;                 ///< Total reward.
  double normalized_distance = 0.0;    ///< dn to the current subgoal.
  bool switched = false;               ///< The relay moved on after this step.
  bool action_timeout = false;         ///< No action arrived: the robot held still.
  std::optional<std::array<float, Action::kSize>> action;  ///< The policy's (none on a timeout).
  int policy_goal_index = -1;  ///< The subgoal the policy says it was conditioned on.
  int completed = 0;           ///< Ground-truth subtasks of the order complete.
};

/// Draws the reward and normalised distance against the step with subgoal switches and
/// ground-truth completions (name, step) as vertical lines; writes it to `path` (PNG).
void write_reward_trace(const std::vector<RolloutStep>& steps,
                        const std::vector<std::pair<std::string, int>>& completions,
                        const std::string& path);

}  // namespace uvd::sim
