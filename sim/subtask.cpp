#include "sim/subtask.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace uvd::sim {
namespace {

const std::array<std::string, kNumSubtasks> kNames = {
    "microwave",    "kettle",        "bottom_burner", "top_burner",
    "light_switch", "slide_cabinet", "hinge_cabinet"};

std::string valid_names() {
  std::string out;
  for (const auto& n : kNames) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<Subtask> default_task_set() {
  return {Subtask::kMicrowave, Subtask::kKettle, Subtask::kBottomBurner, Subtask::kLightSwitch};
}

const std::string& subtask_name(Subtask subtask) { return kNames.at(subtask_index(subtask)); }

Subtask parse_subtask(const std::string& name) {
  for (int i = 0; i < kNumSubtasks; ++i) {
    if (kNames[i] == name) return kAllSubtasks[i];
  }
  throw std::invalid_argument("unknown subtask '" + name + "' (valid: " + valid_names() + ")");
}

std::vector<Subtask> parse_task_order(const std::string& text) {
  std::vector<Subtask> order;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    const Subtask subtask = parse_subtask(item);
    if (std::find(order.begin(), order.end(), subtask) != order.end()) {
      throw std::invalid_argument("task order: subtask '" + item + "' appears twice");
    }
    order.push_back(subtask);
  }
  if (order.empty())
    throw std::invalid_argument("task order: empty (valid: " + valid_names() + ")");
  return order;
}

std::string format_task_order(const std::vector<Subtask>& order) {
  std::string out;
  for (Subtask s : order) out += (out.empty() ? "" : ",") + subtask_name(s);
  return out;
}

std::string default_episode_id(const std::vector<Subtask>& order, std::uint64_t seed) {
  static const std::array<const char*, kNumSubtasks> codes = {"mw", "kt", "bb", "tb",
                                                              "ls", "sc", "hc"};
  std::string id = "kitchen";
  for (Subtask s : order) id += std::string("-") + codes[subtask_index(s)];
  return id + "-s" + std::to_string(seed);
}

std::vector<std::vector<Subtask>> all_orders(std::vector<Subtask> set) {
  std::sort(set.begin(), set.end());
  std::vector<std::vector<Subtask>> orders;
  do {
    orders.push_back(set);
  } while (std::next_permutation(set.begin(), set.end()));
  return orders;
}

}  // namespace uvd::sim
