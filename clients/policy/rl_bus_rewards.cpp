#include "clients/policy/rl_bus_rewards.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/shard.h"

namespace uvd::policy {
namespace {

constexpr std::chrono::milliseconds kDemoFramePeriod{5};

std::string task_id_of(const TaskDemo& task, const std::string& encoder_fingerprint) {
  std::uint64_t hash = proto::stable_hash(encoder_fingerprint);
  for (const uvd::image_data_t& frame : task.wire_frames) {
    hash = proto::stable_hash(
        std::string_view(reinterpret_cast<const char*>(frame.data.data()), frame.data.size()),
        hash);
  }
  return fmt::format("rl-{:016x}", hash);
}

bool is_unknown_task(const client::ClientError& e) {
  return e.error && proto::error_code_from_wire(e.error->code) == proto::ErrorCode::kUnknownTask;
}

class BusRewards : public EnvRewards {
 public:
  BusRewards(const BusRewardsSpec& spec, const TaskDemo& task,
             const std::string& encoder_fingerprint)
      : spec_(spec),
        bus_(bus::make_lcm_bus(spec.lcm_url)),
        client_(*bus_, spec.prefix),
        task_id_(task_id_of(task, encoder_fingerprint)),
        last_goal_(static_cast<int>(task.subgoals.size()) - 1) {
    const uvd::status_t status = wait_for_uvdd();
    if (status.encoder != encoder_fingerprint)
      throw std::runtime_error("--reward-source bus: uvdd's encoder has fingerprint " +
                               status.encoder + ", this process's " + encoder_fingerprint +
                               ": start uvdd with the same --encoder");
    const uvd::subgoals_t stored = store_task(task);
    const std::vector<int> frames(stored.subgoal_frames.begin(), stored.subgoal_frames.end());
    if (frames != task.subgoals)
      throw std::runtime_error(fmt::format(
          "--reward-source bus: uvdd's task {} has subgoals at frames {}, the demo decomposes "
          "here to {}: give uvdd and uvd-policy rl the same decomposition options",
          task_id_, fmt::join(frames, ","), fmt::join(task.subgoals, ",")));
    const auto reward_mode =
        spec.final_goal_only ? client::RewardMode::kFinalGoal : client::RewardMode::kUvd;
    for (int i = 0; i < spec.envs; ++i)
      client_.follow_task(stream(i), task_id_, client::GoalMode::kDistance, reward_mode,
                          spec.timeout);
  }

  std::vector<EnvReward> observe(const std::vector<EnvObservation>& observations,
                                 const Embeddings&) override {
    for (const EnvObservation& o : observations) {
      uvd::frame_t frame{};
      frame.utime = bus::now_utime();
      frame.stream = stream(o.env);
      frame.episode = o.episode;
      frame.frame_index = o.frame;
      frame.role = static_cast<std::int8_t>(client::Role::kLive);
      frame.image = *o.image;
      client_.send_frame(frame);
    }
    std::vector<EnvReward> out(observations.size());
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const EnvObservation& o = observations[k];
      uvd::goal_t goal;
      try {
        goal = client_.wait_goal(stream(o.env), o.episode, o.frame, spec_.timeout);
      } catch (const client::ClientError& e) {
        throw std::runtime_error(std::string("--reward-source bus: ") + e.what());
      }
      out[k].reward = goal.reward.total;
      out[k].goal = goal.goal_index;
      out[k].next_goal = std::min(goal.next_goal_index, last_goal_);
    }
    return out;
  }

 private:
  std::string stream(int env) const { return spec_.stream + "-" + std::to_string(env); }

  uvd::status_t wait_for_uvdd() {
    try {
      return client_.wait_status(spec_.timeout + std::chrono::seconds(2));
    } catch (const client::ClientError& e) {
      throw std::runtime_error("--reward-source bus: no uvdd on " + spec_.lcm_url + " (prefix " +
                               spec_.prefix + "): " + e.what());
    }
  }

  // The stored task of the demo: fetched if uvdd has it, else recorded from its wire frames.
  uvd::subgoals_t store_task(const TaskDemo& task) {
    try {
      return client_.fetch_task_subgoals(task_id_, spec_.timeout);
    } catch (const client::ClientError& e) {
      if (!is_unknown_task(e))
        throw std::runtime_error("--reward-source bus: task " + task_id_ + ": " + e.what());
    }
    const std::string demo_stream = spec_.stream + "-demo";
    try {
      client_.begin_demo(demo_stream, task_id_);
      for (std::size_t t = 0; t < task.wire_frames.size(); ++t) {
        uvd::frame_t frame{};
        frame.utime = bus::now_utime();
        frame.stream = demo_stream;
        frame.episode = task_id_;
        frame.frame_index = static_cast<int>(t);
        frame.role = static_cast<std::int8_t>(client::Role::kDemo);
        frame.image = task.wire_frames[t];
        client_.send_frame(frame);
        client_.handle(0);
        // uvdd takes --max-stream-rate messages per second per stream (240, 1 s burst).
        std::this_thread::sleep_for(kDemoFramePeriod);
      }
      const uvd::subgoals_t subgoals = client_.finish_demo(
          demo_stream, task_id_, static_cast<int>(task.wire_frames.size()), spec_.timeout * 10);
      if (!subgoals.stored)
        throw std::runtime_error("uvdd did not store it (" +
                                 std::to_string(subgoals.missing_frames.size()) +
                                 " frames missing)");
      return subgoals;
    } catch (const std::exception& e) {
      throw std::runtime_error("--reward-source bus: recording the task demo as " + task_id_ +
                               ": " + e.what());
    }
  }

  BusRewardsSpec spec_;
  std::unique_ptr<bus::Bus> bus_;
  client::Client client_;
  std::string task_id_;
  int last_goal_;
};

}  // namespace

std::unique_ptr<EnvRewards> make_bus_rewards(const BusRewardsSpec& spec, const TaskDemo& task,
                                             const std::string& encoder_fingerprint) {
  return std::make_unique<BusRewards>(spec, task, encoder_fingerprint);
}

}  // namespace uvd::policy
