/// @file The mode name tables.

#include "proto_lcm/modes.h"

#include <stdexcept>
#include <utility>

#include "uvd/control_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::proto {
namespace {

using Entry = std::pair<std::string, std::int8_t>;

const std::vector<Entry>& goal_modes() {
  static const std::vector<Entry> entries = {
      {"budgeted", uvd::control_t::GOAL_MODE_BUDGETED},
      {"distance", uvd::control_t::GOAL_MODE_DISTANCE},
      {"nearest", uvd::control_t::GOAL_MODE_NEAREST},
  };
  return entries;
}

const std::vector<Entry>& reward_modes() {
  static const std::vector<Entry> entries = {
      {"uvd", uvd::control_t::REWARD_MODE_UVD},
      {"final-goal", uvd::control_t::REWARD_MODE_FINAL_GOAL},
  };
  return entries;
}

std::vector<std::string> names_of(const std::vector<Entry>& entries) {
  std::vector<std::string> names;
  for (const auto& [name, value] : entries) names.push_back(name);
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : "|") + n;
  return out;
}

std::int8_t from_name(const std::vector<Entry>& entries, const std::string& name,
                      std::int8_t default_value, const std::string& what) {
  if (name == kDefaultModeName) return default_value;
  for (const auto& [n, value] : entries) {
    if (n == name) return value;
  }
  throw std::invalid_argument(what + ": '" + name + "' is not " + kDefaultModeName + "|" +
                              joined(names_of(entries)));
}

std::string to_name(const std::vector<Entry>& entries, std::int8_t value, std::int8_t default_value,
                    const std::string& what) {
  if (value == default_value) return kDefaultModeName;
  for (const auto& [name, v] : entries) {
    if (v == value) return name;
  }
  throw std::invalid_argument(what + ": unknown value " + std::to_string(int{value}));
}

}  // namespace

const std::vector<std::string>& goal_mode_names() {
  static const std::vector<std::string> names = names_of(goal_modes());
  return names;
}

const std::vector<std::string>& reward_mode_names() {
  static const std::vector<std::string> names = names_of(reward_modes());
  return names;
}

std::int8_t goal_mode_from_name(const std::string& name) {
  return from_name(goal_modes(), name, uvd::control_t::GOAL_MODE_DEFAULT, "goal_mode");
}

std::int8_t reward_mode_from_name(const std::string& name) {
  return from_name(reward_modes(), name, uvd::control_t::REWARD_MODE_DEFAULT, "reward_mode");
}

std::string goal_mode_name(std::int8_t mode) {
  return to_name(goal_modes(), mode, uvd::control_t::GOAL_MODE_DEFAULT, "goal_mode");
}

std::string reward_mode_name(std::int8_t mode) {
  return to_name(reward_modes(), mode, uvd::control_t::REWARD_MODE_DEFAULT, "reward_mode");
}

std::vector<std::string> with_default_mode(const std::vector<std::string>& names) {
  std::vector<std::string> out{kDefaultModeName};
  out.insert(out.end(), names.begin(), names.end());
  return out;
}

const char* frame_role_name(std::int8_t role) {
  switch (role) {
    case frame_t::ROLE_DEMO:
      return "demo";
    case frame_t::ROLE_LIVE:
      return "live";
    case frame_t::ROLE_EMBED_ONLY:
      return "embed";
    default:
      return "-";
  }
}

}  // namespace uvd::proto
