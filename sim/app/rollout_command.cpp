/// @file `uvd-sim rollout`: the kitchen on the bus. Each control step it sends the camera frame
/// to uvdd (live), publishes the privileged state (SIM_STATE, for an expert) and the observation
/// (SIM_OBS, what a policy sees), and applies the action a policy process answers
/// with (holding still on a timeout); logs rewards, subgoal switches and ground truth.

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/sim_action.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/demo_report.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/sim_state_t.hpp"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {"order",
                                           "seed",
                                           "task",
                                           "width",
                                           "height",
                                           "max-steps",
                                           "lcm-url",
                                           "prefix",
                                           "stream",
                                           "episode",
                                           "action-timeout-ms",
                                           "goal-timeout-ms",
                                           "rate",
                                           "report",
                                           "quiet"};

using Clock = std::chrono::steady_clock;

/// Collects the actions of the running rollout, by step.
struct ActionInbox {
  std::string episode;
  std::map<int, uvd::sim_action_t> actions;
  int foreign = 0;  // actions for other rollouts (ignored)

  void on_action(const uvd::sim_action_t& action, const bus::Received&) {
    if (action.episode != episode) {
      ++foreign;
      return;
    }
    actions[action.step] = action;
  }
};

uvd::sim_observation_t observation(const KitchenEnv& env, const SimConfig& config,
                                   const std::string& episode, int step, const cv::Mat& rgb,
                                   std::int64_t utime) {
  uvd::sim_observation_t obs;
  obs.utime = utime;
  obs.stream = config.stream;
  obs.episode = episode;
  obs.step = step;
  obs.image = proto::wire_image(rgb);
  const Eigen::VectorXf proprio = env.proprio();
  obs.proprio.assign(proprio.data(), proprio.data() + proprio.size());
  obs.num_proprio = static_cast<int>(obs.proprio.size());
  return obs;
}

/// The privileged state of the same step, for experts and evaluation (never the policy).
uvd::sim_state_t state(const KitchenEnv& env, const SimConfig& config, const std::string& episode,
                       int step, std::int64_t utime, const std::vector<Subtask>& order) {
  uvd::sim_state_t st;
  st.utime = utime;
  st.stream = config.stream;
  st.episode = episode;
  st.step = step;
  st.seed = static_cast<std::int64_t>(env.seed());
  st.task_order = format_task_order(order);
  st.qpos = env.qpos();
  st.nq = static_cast<int>(st.qpos.size());
  st.grasped = env.grasped() ? static_cast<std::int8_t>(subtask_index(*env.grasped())) : -1;
  const auto done = env.completed();
  for (Subtask s : order) st.completed.push_back(done[subtask_index(s)]);
  st.num_subtasks = static_cast<int>(st.completed.size());
  return st;
}

int count_done(const KitchenEnv& env, const std::vector<Subtask>& order) {
  int n = 0;
  for (Subtask s : order) n += env.completion_steps()[subtask_index(s)] ? 1 : 0;
  return n;
}

/// What the rollout tallies step by step: printed at the end and written to the report.
struct RolloutTally {
  std::vector<RolloutStep> log;
  std::vector<std::pair<std::string, int>> completions;  // ground truth: subtask, step
  double total_return = 0.0;
  int switches = 0, timeouts = 0, goal_timeouts = 0;
  bool relay_done = false;
};

std::string episode_name(const SimConfig& config) {
  if (!config.episode.empty()) return config.episode;
  return "rollout-s" + std::to_string(config.seed) + "-" + std::to_string(bus::now_utime() / 1000);
}

void print_uvdd_error(const uvd::error_t& e) {
  std::cerr << "uvdd error on " << e.stream << "/" << e.episode << " frame " << e.frame_index
            << ": " << e.text << "\n";
}

/// Waits for uvdd's goal for `step` and notes its reward and subgoal switch (a timeout is
/// counted and printed, the step keeps no goal).
void take_goal(client::Client& client, const SimConfig& config, const std::string& episode,
               RolloutStep& step, RolloutTally& tally) {
  const int t = step.step;
  try {
    const uvd::goal_t goal = client.wait_goal(config.stream, episode, t,
                                              std::chrono::milliseconds(config.goal_timeout_ms));
    step.goal_index = goal.goal_index;
    step.next_goal_index = goal.next_goal_index;
    step.reward = goal.reward.total;
    step.normalized_distance = goal.normalized_distance;
    step.switched = goal.switched;
    tally.total_return += goal.reward.total;
    tally.relay_done = goal.done;
    if (goal.switched) {
      ++tally.switches;
      std::printf("rollout: step %4d  subgoal switch g%d -> g%d of %d%s  (dn %.3f, return %.2f)\n",
                  t, goal.goal_index, goal.next_goal_index, goal.num_goals,
                  goal.forced ? " (budget)" : "", goal.normalized_distance, tally.total_return);
    }
  } catch (const client::ClientError& e) {
    ++tally.goal_timeouts;
    std::printf("rollout: step %4d  no goal from uvdd: %s\n", t, e.what());
  }
}

/// The policy's action for `step`, handling the bus until it arrives or the timeout passes;
/// on a timeout the robot holds still (counted in the step and the tally).
Action take_action(bus::Bus& bus, ActionInbox& inbox, const KitchenEnv& env,
                   const SimConfig& config, RolloutStep& step, RolloutTally& tally) {
  const int t = step.step;
  const auto deadline = Clock::now() + std::chrono::milliseconds(config.action_timeout_ms);
  while (!inbox.actions.count(t) && Clock::now() < deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    bus.handle(static_cast<int>(std::max<long long>(1, left.count())));
  }
  const auto it = inbox.actions.find(t);
  if (it == inbox.actions.end()) {
    step.action_timeout = true;
    ++tally.timeouts;
    return Action::hold(env.gripper_closed() ? 1.0 : -1.0);
  }
  const proto::ActionValues values = proto::action_values(it->second);
  step.action = values;
  step.policy_goal_index = it->second.goal_index;
  const Action action = Action::from_array(values.data());
  inbox.actions.erase(inbox.actions.begin(), std::next(it));
  return action;
}

/// Steps the kitchen and notes (and prints) the subtasks of the order this step completed.
void step_env(KitchenEnv& env, const Action& action, const std::vector<Subtask>& order,
              RolloutStep& step, RolloutTally& tally) {
  const int done_before = count_done(env, order);
  env.step(action);
  step.completed = count_done(env, order);
  if (step.completed == done_before) return;
  for (Subtask s : order) {
    const auto& c = env.completion_steps()[subtask_index(s)];
    if (c && *c == env.steps()) {
      tally.completions.emplace_back(subtask_name(s), step.step + 1);
      std::printf("rollout: step %4d  ground truth: %s done (%d/%zu), return %.2f\n", step.step + 1,
                  subtask_name(s).c_str(), step.completed, order.size(), tally.total_return);
    }
  }
}

void print_progress(const RolloutStep& step, const RolloutTally& tally) {
  std::printf("rollout: step %4d  goal %s  reward %+.3f  dn %.3f  return %.2f\n", step.step,
              step.goal_index ? ("g" + std::to_string(*step.goal_index)).c_str() : "-", step.reward,
              step.normalized_distance, tally.total_return);
}

void print_summary(const RolloutTally& tally, int done, std::size_t subtasks) {
  std::printf(
      "rollout: %zu steps, return %.2f, %d subgoal switches%s, ground truth %d/%zu "
      "subtasks complete, %d action timeouts (held still), %d goal timeouts\n",
      tally.log.size(), tally.total_return, tally.switches, tally.relay_done ? " (relay done)" : "",
      done, subtasks, tally.timeouts, tally.goal_timeouts);
}

/// `reward_trace.png` and `rollout.json` in the report folder.
void write_report(const SimConfig& config, const std::string& episode,
                  const std::vector<Subtask>& order, const RolloutTally& tally, int done) {
  const std::filesystem::path dir(config.report);
  std::filesystem::create_directories(dir);
  write_reward_trace(tally.log, tally.completions, (dir / "reward_trace.png").string());
  nlohmann::json steps = nlohmann::json::array();
  for (const RolloutStep& s : tally.log) {
    steps.push_back({{"step", s.step},
                     {"goal_index", s.goal_index ? nlohmann::json(*s.goal_index) : nullptr},
                     {"reward", s.reward},
                     {"normalized_distance", s.normalized_distance},
                     {"switched", s.switched},
                     {"action_timeout", s.action_timeout},
                     {"action", s.action ? nlohmann::json(*s.action) : nullptr},
                     {"policy_goal_index", s.policy_goal_index},
                     {"completed", s.completed}});
  }
  nlohmann::json gt = nlohmann::json::object();
  for (const auto& [name, step] : tally.completions) gt[name] = step;
  const nlohmann::json json = {{"episode", episode},
                               {"task", config.task},
                               {"task_order", format_task_order(order)},
                               {"seed", config.seed},
                               {"width", config.width},
                               {"height", config.height},
                               {"steps", tally.log.size()},
                               {"return", tally.total_return},
                               {"subgoal_switches", tally.switches},
                               {"relay_done", tally.relay_done},
                               {"completed", done},
                               {"subtasks", order.size()},
                               {"ground_truth_completions", gt},
                               {"action_timeouts", tally.timeouts},
                               {"goal_timeouts", tally.goal_timeouts},
                               {"trace", steps}};
  std::ofstream(dir / "rollout.json") << json.dump(2) << "\n";
}

void run(const SimConfig& config) {
  const std::vector<Subtask> order = parse_task_order(config.order);
  if (config.task.empty()) {
    throw std::invalid_argument("--task: required (the task id `uvd-sim record` printed)");
  }
  const std::string episode = episode_name(config);
  auto bus = bus::make_lcm_bus(config.lcm_url);
  client::Client client(*bus, config.prefix);
  client.on_error(print_uvdd_error);
  ActionInbox inbox;
  inbox.episode = episode;
  const proto::Channels channels(config.prefix);
  const bus::Subscription actions =
      bus->subscribe(channels.action, &ActionInbox::on_action, &inbox, 100);

  std::cout << "rollout: waiting for uvdd ...\n" << std::flush;
  client.wait_status(std::chrono::milliseconds(config.goal_timeout_ms + 2000));
  client.follow_task(config.stream, config.task);
  std::cout << "rollout: '" << episode << "' follows task '" << config.task << "' ("
            << format_task_order(order) << "), seed " << config.seed << "; actions on "
            << channels.action << "\n"
            << std::flush;

  KitchenEnv env;
  env.reset(config.seed);
  Renderer renderer(env.model(), config.width, config.height);
  RolloutTally tally;
  int after_done = 0;
  const auto period = std::chrono::duration<double>(config.rate > 0 ? 1.0 / config.rate : 0.0);
  auto next = Clock::now();
  for (int t = 0; t < config.max_steps; ++t) {
    const cv::Mat rgb = renderer.render(env.model(), env.data());
    const std::int64_t utime =
        client.send_frame(config.stream, episode, t, client::Role::kLive, rgb);
    bus->publish(channels.state, state(env, config, episode, t, utime, order));
    bus->publish(channels.observation, observation(env, config, episode, t, rgb, utime));

    RolloutStep step;
    step.step = t;
    take_goal(client, config, episode, step, tally);
    step_env(env, take_action(*bus, inbox, env, config, step, tally), order, step, tally);
    if (!config.quiet && t % 15 == 0) print_progress(step, tally);
    std::fflush(stdout);
    tally.log.push_back(step);
    if (step.completed == static_cast<int>(order.size()) && ++after_done > 3) break;
    next += std::chrono::duration_cast<Clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  const int done = count_done(env, order);
  print_summary(tally, done, order.size());
  if (!config.report.empty()) write_report(config, episode, order, tally, done);
}

}  // namespace

void add_rollout_command(CLI::App& app) {
  add_sim_command(app, "rollout",
                  "Run the kitchen on the bus, stepping with actions from a policy process",
                  kOptions, run);
}

}  // namespace uvd::sim
