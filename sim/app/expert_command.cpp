/// @file `uvd-sim expert`: the scripted demonstrator as a process on the bus, answering a
/// rollout's observations in place of a policy. It mirrors the sim from each observation's
/// privileged state (qpos, task order, grasped part), which a learned policy never sees
/// (`uvd-policy run`), and answers with the expert's action; it logs uvdd's goal for the stream.

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/options/stop_signal.h"
#include "proto_lcm/channels.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/episode.h"
#include "sim/kitchen_env.h"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {"lcm-url", "prefix", "stream", "quiet"};

/// Answers every observation of the configured stream with the expert's action.
class ExpertProcess {
 public:
  ExpertProcess(bus::Bus& bus, const SimConfig& config)
      : bus_(bus), config_(config), channels_(config.prefix) {}

  void on_observation(const uvd::sim_observation_t& obs, const bus::Received&) {
    if (obs.stream != config_.stream) return;
    if (obs.episode != episode_ || !expert_) {
      episode_ = obs.episode;
      const auto seed = static_cast<std::uint64_t>(obs.seed);
      expert_.emplace(parse_task_order(obs.task_order), expert_seed(seed));
      goal_index_ = -1;
      std::printf("expert: new rollout '%s' (%s, seed %llu)\n", obs.episode.c_str(),
                  obs.task_order.c_str(), static_cast<unsigned long long>(seed));
    }
    std::optional<Subtask> grasped;
    if (obs.grasped >= 0 && obs.grasped < kNumSubtasks) grasped = kAllSubtasks[obs.grasped];
    env_.mirror(static_cast<std::uint64_t>(obs.seed), obs.qpos, grasped);
    const Action action = expert_->act(env_);
    uvd::sim_action_t out;
    out.utime = bus::now_utime();
    out.stream = obs.stream;
    out.episode = obs.episode;
    out.step = obs.step;
    const auto a = action.to_array();
    out.dx = a[0];
    out.dy = a[1];
    out.dz = a[2];
    out.gripper = a[3];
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
  const bus::Subscription observations = bus->subscribe(
      proto::Channels(config.prefix).observation, &ExpertProcess::on_observation, &expert, 100);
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
                  "The scripted expert on the bus, answering a rollout's observations (reads the "
                  "sim's privileged state; the demonstrator, not a learned policy)",
                  kOptions, run);
}

}  // namespace uvd::sim
