#pragma once
/// @file The action of one sim control step as uvd.sim_action_t carries it: four floats
/// [dx, dy, dz, gripper]. The size every policy and the simulator agree on comes from here.

#include <array>

#include "uvd/sim_action_t.hpp"

namespace uvd::proto {

/// Floats in one action: sim_action_t's dx, dy, dz and gripper.
inline constexpr int kActionSize = 4;

/// An action in flat form [dx, dy, dz, gripper].
using ActionValues = std::array<float, kActionSize>;

/// The flat form of `action`'s dx, dy, dz, gripper.
inline ActionValues action_values(const uvd::sim_action_t& action) {
  return {action.dx, action.dy, action.dz, action.gripper};
}

/// Sets `action`'s dx, dy, dz, gripper from the flat form.
inline void set_action_values(uvd::sim_action_t& action, const ActionValues& values) {
  action.dx = values[0];
  action.dy = values[1];
  action.dz = values[2];
  action.gripper = values[3];
}

}  // namespace uvd::proto
