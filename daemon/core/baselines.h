#pragma once
/// @file Baseline subgoal selections for comparison studies.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace uvd {

/// The final frame only.
std::vector<int> final_goal_subgoals(int num_frames);
/// N subgoals equally spaced, the last on the final frame.
std::vector<int> equally_spaced_subgoals(int num_frames, int count);
/// "Near future": a subgoal every K frames, plus the final frame.
std::vector<int> near_future_subgoals(int num_frames, int every);

/// The one parser of the near-future baseline's name, shared by `uvd --method` and
/// `uvd-policy --labels`: "uniform:W" (or its alias "near:W") -> W. nullopt for any other name;
/// throws std::invalid_argument saying what W must be for a bad W (not an integer in
/// [1, 100000000]).
std::optional<int> parse_uniform_window(const std::string& text);
/// N distinct random frames (seeded), plus the final frame, chronological.
std::vector<int> random_subgoals(int num_frames, int count, std::uint64_t seed);
/// Oracle subgoals from known subtask completion frames, plus the final frame.
std::vector<int> oracle_subgoals(int num_frames, const std::vector<int>& completions);

}  // namespace uvd
