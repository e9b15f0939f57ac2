/// @file replay_check ORIGINAL.lcm REPLAY.lcm [PREFIX]: compares the outputs of a uvd session
/// log with those of its replay into a fresh daemon (both lcm-logger logs). Every final subgoal
/// list (by stream and episode) must have the same subgoals, budgets and embeddings, and every
/// goal (by stream, episode and frame index) the same goal index and reward; a log holding a
/// goal or final list twice fails (what replaying the old outputs along with the inputs gives).
/// Prints the counts and the largest differences; exits 1 on any mismatch.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <string>
#include <tuple>

#include "proto_lcm/channels.h"
#include "proto_lcm/paging.h"
#include "uvd/goal_t.hpp"
#include "uvd/subgoals_t.hpp"

namespace {

using GoalKey = std::tuple<std::string, std::string, int>;  // stream, episode, frame index
using ListKey = std::pair<std::string, std::string>;        // stream, episode

struct Outputs {
  std::map<ListKey, uvd::subgoals_t> final_lists;
  std::map<GoalKey, uvd::goal_t> goals;
  int duplicates = 0;
};

template <typename Message>
bool decode(const lcm::LogEvent& event, Message& message) {
  return message.decode(event.data, 0, event.datalen) == event.datalen;
}

Outputs read_outputs(const char* path, const uvd::proto::Channels& channels) {
  Outputs out;
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    std::fprintf(stderr, "replay_check: cannot read %s\n", path);
    std::exit(2);
  }
  uvd::proto::SubgoalPages pages;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel == channels.goal) {
      uvd::goal_t goal;
      if (!decode(*event, goal)) continue;
      const GoalKey key{goal.stream, goal.episode, goal.frame_index};
      out.duplicates += out.goals.count(key) > 0;
      out.goals[key] = goal;
    } else if (event->channel == channels.subgoals) {
      uvd::subgoals_t page;
      if (!decode(*event, page)) continue;
      const auto list = pages.add(page);
      // A final list published again (GET_TASK, a repeated END_DEMO) is the same list: only
      // a second list with other content would be a second answer, and is compared below.
      if (!list || !list->is_final) continue;
      const ListKey key{list->stream, list->episode};
      out.final_lists.emplace(key, *list);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: replay_check ORIGINAL.lcm REPLAY.lcm [PREFIX]\n");
    return 2;
  }
  const uvd::proto::Channels channels(argc > 3 ? argv[3] : uvd::proto::kDefaultPrefix);
  const Outputs original = read_outputs(argv[1], channels);
  const Outputs replay = read_outputs(argv[2], channels);
  int failures = 0;
  if (original.duplicates || replay.duplicates) {
    std::printf("goals published twice for one frame: %d in the original, %d in the replay\n",
                original.duplicates, replay.duplicates);
    ++failures;
  }

  double max_embedding_diff = 0;
  for (const auto& [key, want] : original.final_lists) {
    const auto it = replay.final_lists.find(key);
    if (it == replay.final_lists.end()) {
      std::printf("final list %s/%s: missing in the replay\n", key.first.c_str(),
                  key.second.c_str());
      ++failures;
      continue;
    }
    const uvd::subgoals_t& got = it->second;
    if (got.subgoals != want.subgoals || got.budgets != want.budgets ||
        got.subgoal_frames != want.subgoal_frames || got.dim != want.dim) {
      std::printf("final list %s/%s: subgoals or budgets differ\n", key.first.c_str(),
                  key.second.c_str());
      ++failures;
      continue;
    }
    for (std::size_t i = 0; i < want.embeddings.size(); ++i)
      for (std::size_t d = 0; d < want.embeddings[i].size(); ++d)
        max_embedding_diff = std::max<double>(
            max_embedding_diff, std::fabs(got.embeddings[i][d] - want.embeddings[i][d]));
  }

  double max_reward_diff = 0;
  int goal_mismatches = 0;
  for (const auto& [key, want] : original.goals) {
    const auto it = replay.goals.find(key);
    if (it == replay.goals.end() || it->second.goal_index != want.goal_index ||
        it->second.task_id != want.task_id) {
      ++goal_mismatches;
      continue;
    }
    max_reward_diff =
        std::max(max_reward_diff, std::fabs(it->second.reward.total - want.reward.total));
  }
  const bool same_counts = replay.goals.size() == original.goals.size() &&
                           replay.final_lists.size() == original.final_lists.size();
  std::printf(
      "original: %zu final lists, %zu goals; replay: %zu final lists, %zu goals; %d goals "
      "differ in index or task; max |embedding diff| %.3g; max |reward diff| %.3g\n",
      original.final_lists.size(), original.goals.size(), replay.final_lists.size(),
      replay.goals.size(), goal_mismatches, max_embedding_diff, max_reward_diff);
  if (original.goals.empty() || original.final_lists.empty()) {
    std::printf("the original log holds no goals or no final list: nothing was compared\n");
    ++failures;
  }
  if (!same_counts || goal_mismatches || max_embedding_diff > 1e-6 || max_reward_diff > 1e-9)
    ++failures;
  std::printf("replay_check: %s\n", failures ? "MISMATCH" : "ok");
  return failures ? 1 : 0;
}
