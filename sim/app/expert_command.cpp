/// @file `uvd-sim expert`: the scripted demonstrator as a process on the bus, answering a
/// rollout's steps in place of a policy. It subscribes to the privileged state (sim_state_t on
/// SIM_STATE: qpos, task order, grasped part), which a learned policy never subscribes to
/// (`uvd-policy run` reads only SIM_OBS), mirrors the sim from it and answers each step with the
/// expert's action; it logs uvdd's goal for the stream.

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/options/stop_signal.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/sim_action.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/episode.h"
#include "sim/kitchen_env.h"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_state_t.hpp"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {"lcm-url", "prefix", "stream", "quiet"};

/// Answers every step (its privileged state) of the configured stream with the expert's action.
class ExpertProcess {
 public:
  ExpertProcess(bus::Bus& bus, const SimConfig& config)
      : bus_(bus), config_(config), channels_(config.prefix) {}

  void on_state(const uvd::sim_state_t& st, const bus::Received&) {
    if (st.stream != config_.stream) return;
    if (st.episode != episode_ || !expert_) {
      episode_ = st.episode;
      const auto seed = static_cast<std::uint64_t>(st.seed);
      expert_.emplace(parse_task_order(st.task_order), expert_seed(seed));
      goal_index_ = -1;
      std::printf("expert: new rollout '%s' (%s, seed %llu)\n", st.episode.c_str(),
                  st.task_order.c_str(), static_cast<unsigned long long>(seed));
    }
    std::optional<Subtask> grasped;
    if (st.grasped >= 0 && st.grasped < kNumSubtasks) grasped = kAllSubtasks[st.grasped];
    env_.mirror(static_cast<std::uint64_t>(st.seed), st.qpos, grasped);
    const Action action = expert_->act(env_);
    uvd::sim_action_t out;
    out.utime = bus::now_utime();
    out.stream = st.stream;
    out.episode = st.episode;
    out.step = st.step;
    proto::set_action_values(out, action.to_array());
    out.goal_index = goal_index_;
    bus_.publish(channels_.action, out);
    ++answered_;
  }

  void on_goal(const uvd::goal_t& goal) {
    if (goal.stream != config_.stream || goal.episode != episode_) return;
    if (goal.next_goal_index != goal_index_ && !config_.quiet) {
      std::printf("expert: uvdd's goal is subgoal g%d of %d (frame %d of the demo)\n",
                  goal.next_goal_index, goal.num_goals, goal.next_goal_frame);
    }
    goal_index_ = goal.next_goal_index;
  }

  int answered() const { return answered_; }

 private:
  bus::Bus& bus_;
  const SimConfig& config_;
  proto::Channels channels_;
  KitchenEnv env_;
  std::optional<ScriptedExpert> expert_;
  std::string episode_;
  int goal_index_ = -1;
  int answered_ = 0;
};

void run(const SimConfig& config) {
  auto bus = bus::make_lcm_bus(config.lcm_url);
  client::Client client(*bus, config.prefix);
  ExpertProcess expert(*bus, config);
  const bus::Subscription states =
      bus->subscribe(proto::Channels(config.prefix).state, &ExpertProcess::on_state, &expert, 100);
  client.on_goal([&expert](const uvd::goal_t& goal) { expert.on_goal(goal); });
  options::install_stop_handlers();
  std::printf("expert: scripted expert serving stream '%s' (Ctrl-C to stop)\n",
              config.stream.c_str());
  std::fflush(stdout);
  while (!options::stop_requested()) {
    client.handle(100);
    std::fflush(stdout);
  }
  std::printf("expert: stopped after %d actions\n", expert.answered());
}

}  // namespace

void add_expert_command(CLI::App& app) {
  add_sim_command(app, "expert",
                  "The scripted expert on the bus, answering a rollout's steps (reads the sim's "
                  "privileged state on SIM_STATE; the demonstrator, not a learned policy)",
                  kOptions, run);
}

}  // namespace uvd::sim
