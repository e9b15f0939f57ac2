#include "clients/policy/rl_run.h"

#include <sys/resource.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "sim/kitchen_env.h"

namespace uvd::policy {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The evaluation's episodes: a stream no training run draws from (those use --seed).
constexpr std::uint64_t kEvaluationStream = 0x5EED0E7A1ull;

// User plus system CPU time of the whole process so far.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

void append(std::vector<float>& to, const EnvMatrix& rows) {
  to.insert(to.end(), rows.data(), rows.data() + rows.size());
}

}  // namespace

void validate(const RlSpec& spec) {
  validate(spec.ppo);
  if (spec.env_steps < 1) throw std::invalid_argument("env-steps: must be >= 1");
  if (spec.env.count * spec.ppo.rollout_steps < 2 * spec.ppo.minibatches)
    throw std::invalid_argument(
        "minibatches: each needs two samples at least, and a rollout has envs x rollout-steps = " +
        std::to_string(spec.env.count * spec.ppo.rollout_steps));
}

void train_ppo(PpoAgent& agent, const RlSpec& spec, encode::Encoder& encoder,
               const Embeddings& subgoals, RlProgress& progress, const RlUpdateDone& done,
               EnvRewards* reward_source) {
  validate(spec);
  RlEnvSpec env_spec = spec.env;
  env_spec.first_episode = progress.episodes;
  const EnvTimes times_before = progress.env_times;
  // Building the environments resets and renders each one: counted with the training time, as
  // its physics, render and encoder times are.
  const auto build_start = Clock::now();
  const double build_cpu_start = process_cpu_seconds();
  KitchenEnvs envs(env_spec, encoder, subgoals, reward_source);
  progress.seconds += seconds_since(build_start);
  progress.cpu_seconds += process_cpu_seconds() - build_cpu_start;
  const int n = envs.count();
  std::vector<float> rewards, dones;
  while (progress.env_steps < spec.env_steps) {
    const auto rollout_start = Clock::now();
    const double cpu_start = process_cpu_seconds();
    Rollout rollout;
    rollout.steps = spec.ppo.rollout_steps;
    rollout.envs = n;
    std::vector<EpisodeEnd> ended;
    for (int t = 0; t < spec.ppo.rollout_steps; ++t) {
      auto start = Clock::now();
      PolicySample sample = agent.sample(envs.inputs());
      progress.act_seconds += seconds_since(start);
      append(rollout.inputs, sample.inputs);
      append(rollout.actions, sample.actions);
      rollout.log_probs.insert(rollout.log_probs.end(), sample.log_probs.begin(),
                               sample.log_probs.end());
      rollout.values.insert(rollout.values.end(), sample.values.begin(), sample.values.end());
      const std::vector<EpisodeEnd> now = envs.step(sample.actions, rewards, dones);
      ended.insert(ended.end(), now.begin(), now.end());
      const std::vector<float> scaled = agent.scale_rewards(rewards, dones);
      rollout.rewards.insert(rollout.rewards.end(), scaled.begin(), scaled.end());
      rollout.dones.insert(rollout.dones.end(), dones.begin(), dones.end());
    }
    auto start = Clock::now();
    rollout.last_values = agent.values(envs.inputs());
    progress.act_seconds += seconds_since(start);
    const double fraction = static_cast<double>(progress.env_steps) / spec.env_steps;
    const double lr =
        spec.anneal_lr ? spec.ppo.learning_rate * (1.0 - fraction) : spec.ppo.learning_rate;
    start = Clock::now();
    progress.last_update = agent.update(rollout, lr);
    progress.update_seconds += seconds_since(start);

    progress.env_steps += static_cast<std::int64_t>(spec.ppo.rollout_steps) * n;
    ++progress.updates;
    progress.episodes = env_spec.first_episode + envs.episodes_started();
    const EnvTimes& t = envs.times();
    progress.env_times.physics = times_before.physics + t.physics;
    progress.env_times.physics_wait = times_before.physics_wait + t.physics_wait;
    progress.env_times.render = times_before.render + t.render;
    progress.env_times.encode = times_before.encode + t.encode;
    progress.env_times.reward = times_before.reward + t.reward;
    if (!ended.empty()) {
      CurvePoint point;
      point.env_steps = progress.env_steps;
      point.episodes = static_cast<int>(ended.size());
      for (const EpisodeEnd& e : ended) {
        point.episode_return += e.episode_return / point.episodes;
        point.success += (e.success ? 1.0 : 0.0) / point.episodes;
        point.completion += e.completion / point.episodes;
      }
      progress.curve.push_back(point);
    }
    progress.seconds += seconds_since(rollout_start);
    progress.cpu_seconds += process_cpu_seconds() - cpu_start;
    if (done) done(progress);
  }
}

RlEvaluation evaluate_greedy(PpoAgent& agent, RlEnvSpec env, int episodes, encode::Encoder& encoder,
                             const Embeddings& subgoals) {
  if (episodes < 1) throw std::invalid_argument("eval-episodes: must be >= 1");
  env.count = episodes;
  env.seed_stream = kEvaluationStream;
  env.first_episode = 0;
  KitchenEnvs envs(env, encoder, subgoals);
  std::vector<float> rewards, dones;
  std::vector<EpisodeEnd> ended;
  for (int t = 0; t < env.max_steps; ++t) {
    const std::vector<EpisodeEnd> now = envs.step(agent.greedy(envs.inputs()), rewards, dones);
    ended.insert(ended.end(), now.begin(), now.end());
  }
  RlEvaluation out;
  out.episodes = static_cast<int>(ended.size());
  for (const EpisodeEnd& e : ended) {
    out.episode_return += e.episode_return / out.episodes;
    out.success += (e.success ? 1.0 : 0.0) / out.episodes;
    out.completion += e.completion / out.episodes;
  }
  return out;
}

}  // namespace uvd::policy
