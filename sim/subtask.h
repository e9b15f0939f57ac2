#pragma once
/// @file The seven kitchen subtasks, their names and task-order parsing.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace uvd::sim {

/// One manipulable part of the kitchen and the subtask of bringing it to its goal state.
enum class Subtask {
  kMicrowave,     ///< Open the microwave door (hinge).
  kKettle,        ///< Move the kettle onto the blue pad.
  kBottomBurner,  ///< Turn the left knob: the left burner glows.
  kTopBurner,     ///< Turn the right knob: the right burner glows.
  kLightSwitch,   ///< Flip the light switch: the lamp lights up.
  kSlideCabinet,  ///< Slide the upper-left cabinet door open.
  kHingeCabinet,  ///< Swing the upper-right cabinet door open.
};

/// Number of subtasks.
inline constexpr int kNumSubtasks = 7;

/// Every subtask in declaration order.
inline constexpr std::array<Subtask, kNumSubtasks> kAllSubtasks = {
    Subtask::kMicrowave,   Subtask::kKettle,       Subtask::kBottomBurner, Subtask::kTopBurner,
    Subtask::kLightSwitch, Subtask::kSlideCabinet, Subtask::kHingeCabinet};

/// The FrankaKitchen-style default four: microwave, kettle, bottom burner, light switch.
std::vector<Subtask> default_task_set();

/// Snake-case name, e.g. "bottom_burner".
const std::string& subtask_name(Subtask subtask);

/// Index in kAllSubtasks.
inline int subtask_index(Subtask subtask) { return static_cast<int>(subtask); }

/// Parses one name; throws std::invalid_argument listing the valid names.
Subtask parse_subtask(const std::string& name);

/// Parses a comma-separated order, e.g. "microwave,kettle,light_switch,slide_cabinet".
/// Throws std::invalid_argument for an unknown name, a repeat or an empty list.
std::vector<Subtask> parse_task_order(const std::string& text);

/// Comma-separated names.
std::string format_task_order(const std::vector<Subtask>& order);

/// A short task/episode id for an order and seed, e.g. "kitchen-mw-kt-bb-ls-s0" (valid as a
/// uvdd task id).
std::string default_episode_id(const std::vector<Subtask>& order, std::uint64_t seed);

/// Every permutation of `set` (lexicographic in kAllSubtasks order), e.g. 24 for four subtasks.
std::vector<std::vector<Subtask>> all_orders(std::vector<Subtask> set);

}  // namespace uvd::sim
