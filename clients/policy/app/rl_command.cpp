/// @file `uvd-policy rl`: PPO in the kitchen with the UVD reward of one task demonstration (or
/// the final-goal baseline); writes OUT/checkpoint (resumable), curves.png and card.json.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/app/rl_report.h"
#include "clients/policy/policy.h"
#include "clients/policy/rl_bus_rewards.h"
#include "clients/policy/rl_checkpoint.h"
#include "clients/policy/rl_reward_trace.h"
#include "clients/policy/rl_rewards.h"
#include "clients/policy/rl_run.h"
#include "clients/policy/rl_task.h"
#include "clients/term/progress_bar.h"
#include "daemon/encode/encoder.h"
#include "sim/kitchen_env.h"

namespace uvd::policy {
namespace {

RlSpec rl_spec(const PolicyConfig& config) {
  RlSpec spec;
  spec.ppo = ppo_params(config);
  spec.env_steps = config.env_steps;
  spec.env.count = config.envs;
  spec.env.width = config.width;
  spec.env.height = config.height;
  spec.env.max_steps = config.max_steps;
  spec.env.physics_threads = config.env_threads;
  spec.env.reward.epsilon = config.epsilon;
  spec.env.reward.final_goal_only = config.reward == "final";
  spec.env.seed_stream = config.seed;
  return spec;
}

std::vector<sim::Subtask> reported_order(const PolicyConfig& config, const TaskDemo& task) {
  if (config.tasks.empty()) return task.order;
  try {
    return sim::parse_task_order(config.tasks);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--tasks: ") + e.what());
  }
}

// What a resumed run must share with the run it goes on from.
nlohmann::json run_settings(const PolicyConfig& config, const encode::Encoder& encoder,
                            const RlSpec& spec, const TaskDemo& task) {
  return {{"task_demo", task.folder},
          {"subgoals", task.subgoals},
          {"reward", config.reward},
          {"encoder", encoder.name()},
          {"encoder_fingerprint", encoder.fingerprint()},
          {"tasks", sim::format_task_order(spec.env.order)},
          {"envs", spec.env.count},
          {"width", spec.env.width},
          {"height", spec.env.height},
          {"max_steps", spec.env.max_steps},
          {"rollout_steps", spec.ppo.rollout_steps},
          {"hidden", spec.ppo.hidden},
          {"seed", config.seed}};
}

nlohmann::json ppo_json(const PpoParams& p) {
  return {{"learning_rate", p.learning_rate},
          {"discount", p.discount},
          {"gae_lambda", p.gae_lambda},
          {"clip", p.clip},
          {"epochs", p.epochs},
          {"minibatches", p.minibatches},
          {"value_coef", p.value_coef},
          {"entropy_coef", p.entropy_coef},
          {"max_grad_norm", p.max_grad_norm},
          {"hidden", p.hidden},
          {"init_log_std", p.init_log_std},
          {"rollout_steps", p.rollout_steps}};
}

std::string evaluation_text(const RlEvaluation& e) {
  return fmt::format("return {:.2f}, success {:.2f}, completion {:.2f}", e.episode_return,
                     e.success, e.completion);
}

// "physics (or waiting for it) 41%, render 22%, ..." of the training wall time (the main
// thread's), and how busy the physics threads were.
std::string time_shares(const RlProgress& p) {
  const double total = std::max(p.seconds, 1e-9);
  const auto share = [&](double s) { return 100.0 * s / total; };
  const EnvTimes& t = p.env_times;
  const double other = p.seconds - t.physics_wait - t.render - t.encode - t.reward - p.act_seconds -
                       p.update_seconds;
  return fmt::format(
      "physics (or waiting for it) {:.0f}%, render {:.0f}%, encoder {:.0f}%, reward {:.0f}%, "
      "network act {:.0f}%, PPO update {:.0f}%, other {:.0f}%; physics itself {:.0f}%",
      share(t.physics_wait), share(t.render), share(t.encode), share(t.reward),
      share(p.act_seconds), share(p.update_seconds), share(other), share(t.physics));
}

std::unique_ptr<EnvRewards> reward_source(const PolicyConfig& config, const RlSpec& spec,
                                          const TaskDemo& task, const encode::Encoder& encoder) {
  if (config.reward_source == "process")
    return make_in_process_rewards(spec.env.count, task.subgoal_embeddings, spec.env.reward);
  BusRewardsSpec bus;
  bus.lcm_url = config.lcm_url;
  bus.prefix = config.prefix;
  bus.stream = config.stream;
  bus.envs = spec.env.count;
  bus.final_goal_only = spec.env.reward.final_goal_only;
  bus.timeout = std::chrono::milliseconds(config.goal_timeout_ms);
  return make_bus_rewards(bus, task, encoder.fingerprint());
}

void write_card(const std::string& path, const nlohmann::json& settings, const PpoAgent& agent,
                const RlSpec& spec, const RlCheckpoint& state, const RlEvaluation& after,
                const RewardParams& reward, const std::string& reward_source, int threads) {
  const RlProgress& p = state.progress;
  nlohmann::json card = settings;
  card["command"] = "uvd-policy rl";
  card["parameters"] = agent.parameter_count();
  card["ppo"] = ppo_json(spec.ppo);
  card["reward_source"] = reward_source;
  card["reward_params"] = {{"alpha", reward.alpha},
                           {"beta", reward.final_goal_only ? 0.0 : reward.beta},
                           {"gamma", reward.gamma},
                           {"epsilon", reward.epsilon},
                           {"final_goal_only", reward.final_goal_only}};
  card["env_steps"] = p.env_steps;
  card["updates"] = p.updates;
  card["episodes"] = p.episodes;
  card["env_steps_per_second"] = p.seconds > 0 ? p.env_steps / p.seconds : 0.0;
  card["env_steps_per_cpu_second"] = p.cpu_seconds > 0 ? p.env_steps / p.cpu_seconds : 0.0;
  card["times"] = times_json(p);
  card["threads"] = threads;
  card["env_threads"] = spec.env.physics_threads;
  card["evaluation_before"] = evaluation_json(state.before);
  card["evaluation_after"] = evaluation_json(after);
  card["last_update"] = {{"policy_loss", p.last_update.policy_loss},
                         {"value_loss", p.last_update.value_loss},
                         {"entropy", p.last_update.entropy},
                         {"approx_kl", p.last_update.approx_kl},
                         {"clip_fraction", p.last_update.clip_fraction}};
  card["curve"] = curve_json(p.curve);
  std::ofstream out(path);
  out << card.dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write");
}

void run(const PolicyConfig& config) {
  require(config.task_demo, "task-demo");
  require(config.out, "out");
  const DecomposeParams decompose = decompose_params(config);
  validate(decompose);
  RlSpec spec = rl_spec(config);
  validate(spec);
  if (!config.resume && std::filesystem::exists(checkpoint_dir(config.out)))
    throw std::invalid_argument("--out: " + config.out +
                                " holds a checkpoint already: --resume goes on from it, or "
                                "choose another folder");
  const int threads = set_torch_threads(config.threads);
  // llvmpipe rasterising on the rendering thread itself: a 64 x 64 frame is too small to hand
  // to a thread of its own (measured: docs/rl.md#speed). The environment's value wins.
  setenv("LP_NUM_THREADS", "0", 0);
  auto encoder = encode::make_encoder(config.encoder);
  const TaskDemo task = load_task_demo(config.task_demo, *encoder, decompose);
  spec.env.order = reported_order(config, task);
  if (task.width != spec.env.width || task.height != spec.env.height)
    std::fprintf(stderr,
                 "uvd-policy rl: warning: the task demo's frames are %dx%d, the environments "
                 "render %dx%d: the encoder sees them at different scales\n",
                 task.width, task.height, spec.env.width, spec.env.height);
  const Embeddings& subgoals = task.subgoal_embeddings;
  const int input_dim = 2 * encoder->dim() + static_cast<int>(sim::proprio_fields().size());
  PpoAgent agent(input_dim, sim::Action::kSize, spec.ppo, config.seed);
  const nlohmann::json settings = run_settings(config, *encoder, spec, task);
  RlCheckpoint state;
  state.settings = settings;
  if (config.resume) {
    state = load_checkpoint(config.out, agent, settings);
  } else {
    state.before = evaluate_greedy(agent, spec.env, config.eval_episodes, *encoder, subgoals);
  }
  std::printf(
      "rl: task %s (%d frames, %zu subgoals at frames %s), reward %s, encoder %s, %d envs of "
      "%dx%d, %d steps per episode, %lld parameters, %d torch thread%s%s\n",
      task.folder.c_str(), static_cast<int>(task.embeddings.rows()), task.subgoals.size(),
      fmt::format("{}", fmt::join(task.subgoals, ",")).c_str(), config.reward.c_str(),
      encoder->name().c_str(), spec.env.count, spec.env.width, spec.env.height, spec.env.max_steps,
      static_cast<long long>(agent.parameter_count()), threads, threads == 1 ? "" : "s",
      config.resume ? fmt::format("; resuming at {} env steps", state.progress.env_steps).c_str()
                    : "");
  std::printf("rl: greedy evaluation of the untrained network over %d episodes: %s\n",
              state.before.episodes, evaluation_text(state.before).c_str());
  std::fflush(stdout);

  const std::unique_ptr<EnvRewards> source = reward_source(config, spec, task, *encoder);
  const std::unique_ptr<EnvRewards> traced =
      config.reward_trace.empty() ? nullptr : make_traced_rewards(*source, config.reward_trace);
  EnvRewards& rewards = traced ? *traced : *source;
  if (config.reward_source == "bus")
    std::printf("rl: rewards from uvdd on %s (streams %s-0..%d)\n", config.lcm_url.c_str(),
                config.stream.c_str(), spec.env.count - 1);

  const bool bars = !config.quiet && term::stderr_is_terminal();
  term::ProgressBar progress("rl", bars, "steps", "steps/s");
  const auto bar_steps = [](std::int64_t steps) {
    return static_cast<int>(std::min<std::int64_t>(steps, INT32_MAX));
  };
  train_ppo(
      agent, spec, *encoder, subgoals, state.progress,
      [&](const RlProgress& p) {
        if (!p.curve.empty()) {
          const CurvePoint& last = p.curve.back();
          progress.set_detail(fmt::format("return {:.2f} success {:.2f} completion {:.2f}",
                                          last.episode_return, last.success, last.completion));
        }
        progress.update(bar_steps(p.env_steps), bar_steps(spec.env_steps));
        if (p.updates % config.checkpoint_every == 0) save_checkpoint(config.out, agent, state);
      },
      &rewards);
  progress.finish();
  save_checkpoint(config.out, agent, state);

  const RlEvaluation after =
      evaluate_greedy(agent, spec.env, config.eval_episodes, *encoder, subgoals);
  const RlProgress& p = state.progress;
  const std::string title =
      fmt::format("PPO, {} reward, {} encoder", config.reward, encoder->name());
  write_rl_curves((std::filesystem::path(config.out) / "curves.png").string(), p.curve, title);
  write_card((std::filesystem::path(config.out) / "card.json").string(), settings, agent, spec,
             state, after, spec.env.reward, config.reward_source, threads);
  std::printf(
      "rl: %lld env steps (%d updates) in %.1f s: %.1f env steps/s, %.1f per CPU second (%.1f "
      "CPU s; wall time: %s)\n",
      static_cast<long long>(p.env_steps), p.updates, p.seconds,
      p.seconds > 0 ? p.env_steps / p.seconds : 0.0,
      p.cpu_seconds > 0 ? p.env_steps / p.cpu_seconds : 0.0, p.cpu_seconds, time_shares(p).c_str());
  std::printf("rl: greedy evaluation over %d episodes: untrained %s; trained %s; wrote %s\n",
              after.episodes, evaluation_text(state.before).c_str(), evaluation_text(after).c_str(),
              config.out.c_str());
}

}  // namespace

void add_rl_command(CLI::App& app) {
  add_policy_command(app, "rl",
                     "Reinforcement learning (PPO) in the kitchen with the UVD reward of one task "
                     "demonstration (or the final-goal baseline)",
                     run);
}

}  // namespace uvd::policy
