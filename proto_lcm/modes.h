#pragma once
/// @file Goal and reward mode names (as in flags and config files) and their control_t values;
/// frame role names (as tools print them).

#include <cstdint>
#include <string>
#include <vector>

namespace uvd::proto {

/// The name that selects the daemon's default mode (control_t's *_MODE_DEFAULT).
inline constexpr const char* kDefaultModeName = "default";

/// The names of the goal modes a stream can follow, in order: budgeted, distance, nearest.
const std::vector<std::string>& goal_mode_names();
/// The names of the rewards: uvd, final-goal.
const std::vector<std::string>& reward_mode_names();

/// "default" followed by `names`: what a client's mode option accepts.
std::vector<std::string> with_default_mode(const std::vector<std::string>& names);

/// control_t::GOAL_MODE_* of a name; "default" gives GOAL_MODE_DEFAULT. Throws
/// std::invalid_argument naming the accepted names.
std::int8_t goal_mode_from_name(const std::string& name);
/// control_t::REWARD_MODE_* of a name; "default" gives REWARD_MODE_DEFAULT. Throws
/// std::invalid_argument naming the accepted names.
std::int8_t reward_mode_from_name(const std::string& name);

/// The name of a control_t::GOAL_MODE_* value ("default" for GOAL_MODE_DEFAULT); throws
/// std::invalid_argument for an unknown value.
std::string goal_mode_name(std::int8_t mode);
/// The name of a control_t::REWARD_MODE_* value; throws std::invalid_argument if unknown.
std::string reward_mode_name(std::int8_t mode);

/// The short name of a frame_t::ROLE_* value as tools print it: "demo", "live", "embed"; "-" for
/// any other value (a status line shows what it got, it does not refuse).
const char* frame_role_name(std::int8_t role);

}  // namespace uvd::proto
