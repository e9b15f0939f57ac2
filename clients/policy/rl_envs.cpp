#include "clients/policy/rl_envs.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <string>

#include "clients/policy/ordered_pipeline.h"
#include "proto_lcm/image_codec.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::policy {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void check(const RlEnvSpec& spec, const Embeddings& subgoals, const encode::Encoder& encoder) {
  if (spec.count < 1) throw std::invalid_argument("envs: must be >= 1");
  if (spec.max_steps < 1) throw std::invalid_argument("max-steps: must be >= 1");
  if (spec.physics_threads < 0) throw std::invalid_argument("env-threads: must be >= 0");
  if (spec.order.empty()) throw std::invalid_argument("tasks: no subtask to report");
  if (subgoals.rows() < 1) throw std::invalid_argument("task demo: no subgoals");
  if (subgoals.cols() != encoder.dim())
    throw std::invalid_argument("task demo: subgoal dimension " + std::to_string(subgoals.cols()) +
                                " != encoder '" + encoder.name() + "' dim " +
                                std::to_string(encoder.dim()));
}

}  // namespace

std::uint64_t episode_seed(std::uint64_t stream, std::uint64_t k) {
  return splitmix64(splitmix64(stream) ^ k) >> 1;  // the sim's seeds stay below 2^63
}

struct KitchenEnvs::Impl {
  struct Env {
    sim::KitchenEnv kitchen;
    std::uint64_t seed = 0;  // of the episode
    std::string episode;     // its id on the bus
    int goal = 0;
    double episode_return = 0;
    double physics_seconds = 0;  // written by a physics thread, summed by the caller
  };

  Impl(const RlEnvSpec& s, encode::Encoder& e, const Embeddings& goals, EnvRewards* r)
      : spec(s),
        encoder(e),
        subgoals(s.reward.final_goal_only ? Embeddings(goals.bottomRows(1)) : goals),
        own_rewards(r ? nullptr : make_in_process_rewards(s.count, goals, s.reward)),
        rewards(r ? *r : *own_rewards),
        envs(static_cast<std::size_t>(s.count)),
        wire(static_cast<std::size_t>(s.count)),
        frames(static_cast<std::size_t>(s.count)) {
    const int dim = encoder.dim();
    const int proprio = static_cast<int>(sim::proprio_fields().size());
    inputs.resize(spec.count, 2 * dim + proprio);
    renderer =
        std::make_unique<sim::Renderer>(envs.front().kitchen.model(), spec.width, spec.height);
    start_episodes(every_env());
  }

  // Runs `physics` on environments `which` (on the physics threads), rendering and sending each
  // through the wire codec as soon as its physics is done, then embeds the frames in one call
  // and rewards them.
  std::vector<EnvReward> advance(const std::vector<int>& which,
                                 const std::function<void(Env&)>& physics) {
    const int n = static_cast<int>(which.size());
    double render_seconds = 0, codec_seconds = 0;
    const auto pipeline_start = Clock::now();
    run_ordered_pipeline(
        n, spec.physics_threads,
        [&](int k) {
          Env& env = envs[static_cast<std::size_t>(which[static_cast<std::size_t>(k)])];
          const auto start = Clock::now();
          physics(env);
          env.physics_seconds += seconds_since(start);
        },
        [&](int k) {
          const auto i = static_cast<std::size_t>(which[static_cast<std::size_t>(k)]);
          auto start = Clock::now();
          const cv::Mat frame = renderer->render(envs[i].kitchen.model(), envs[i].kitchen.data());
          render_seconds += seconds_since(start);
          start = Clock::now();
          wire[i] = proto::wire_image(frame);
          frames[static_cast<std::size_t>(k)] = proto::decode(wire[i]);
          codec_seconds += seconds_since(start);
        });
    times.physics_wait += seconds_since(pipeline_start) - render_seconds - codec_seconds;
    times.render += render_seconds;
    auto start = Clock::now();
    embeddings = encoder.encode({frames.begin(), frames.begin() + n});
    times.encode += codec_seconds + seconds_since(start);
    for (Env& env : envs) {
      times.physics += env.physics_seconds;
      env.physics_seconds = 0;
    }
    std::vector<EnvObservation> observations(which.size());
    for (std::size_t k = 0; k < which.size(); ++k) {
      const Env& env = envs[static_cast<std::size_t>(which[k])];
      observations[k] = {which[k], env.episode, env.kitchen.steps(),
                         &wire[static_cast<std::size_t>(which[k])]};
    }
    start = Clock::now();
    std::vector<EnvReward> out = rewards.observe(observations, embeddings);
    times.reward += seconds_since(start);
    return out;
  }

  void write_inputs(int i, int k) {
    const Env& env = envs[static_cast<std::size_t>(i)];
    const int dim = encoder.dim();
    auto row = inputs.row(i);
    row.segment(0, dim) = embeddings.row(k);
    row.segment(dim, dim) = subgoals.row(env.goal);
    row.segment(2 * dim, row.size() - 2 * dim) = env.kitchen.proprio().transpose();
  }

  // 0, 1, ..., count - 1.
  std::vector<int> every_env() const {
    std::vector<int> all(static_cast<std::size_t>(spec.count));
    std::iota(all.begin(), all.end(), 0);
    return all;
  }

  // Resets environments `which` (seeds in order of index) and rewards their first observation
  // (no progress term).
  void start_episodes(const std::vector<int>& which) {
    for (const int i : which) {
      Env& env = envs[static_cast<std::size_t>(i)];
      const std::uint64_t episode = spec.first_episode + started++;
      env.seed = episode_seed(spec.seed_stream, episode);
      env.episode = "ep" + std::to_string(episode);
      env.episode_return = 0;
    }
    const std::vector<EnvReward> answers =
        advance(which, [](Env& env) { env.kitchen.reset(env.seed); });
    for (std::size_t k = 0; k < which.size(); ++k) {
      Env& env = envs[static_cast<std::size_t>(which[k])];
      env.goal = spec.reward.final_goal_only ? 0 : answers[k].next_goal;
      write_inputs(which[k], static_cast<int>(k));
    }
  }

  EpisodeEnd episode_end(const Env& env) const {
    EpisodeEnd end;
    end.episode_return = env.episode_return;
    int completed = 0;
    for (const sim::Subtask s : spec.order)
      completed += env.kitchen.completion_steps()[sim::subtask_index(s)] ? 1 : 0;
    end.completion = static_cast<double>(completed) / static_cast<double>(spec.order.size());
    end.success = completed == static_cast<int>(spec.order.size());
    return end;
  }

  RlEnvSpec spec;
  encode::Encoder& encoder;
  Embeddings subgoals;  // those the policy is conditioned on (the last alone for the baseline)
  std::unique_ptr<EnvRewards> own_rewards;
  EnvRewards& rewards;
  std::vector<Env> envs;
  std::vector<uvd::image_data_t> wire;  // each environment's last frame as sent
  std::vector<cv::Mat> frames;          // the frames being embedded, decoded from `wire`
  Embeddings embeddings;                // their embeddings
  std::unique_ptr<sim::Renderer> renderer;
  EnvMatrix inputs;
  std::uint64_t started = 0;
  EnvTimes times;
};

KitchenEnvs::KitchenEnvs(const RlEnvSpec& spec, encode::Encoder& encoder,
                         const Embeddings& subgoals, EnvRewards* rewards) {
  check(spec, subgoals, encoder);
  impl_ = std::make_unique<Impl>(spec, encoder, subgoals, rewards);
}

KitchenEnvs::~KitchenEnvs() = default;

int KitchenEnvs::count() const { return impl_->spec.count; }
int KitchenEnvs::input_dim() const { return static_cast<int>(impl_->inputs.cols()); }
const EnvMatrix& KitchenEnvs::inputs() const { return impl_->inputs; }
std::uint64_t KitchenEnvs::episodes_started() const { return impl_->started; }
const EnvTimes& KitchenEnvs::times() const { return impl_->times; }

std::vector<EpisodeEnd> KitchenEnvs::step(const EnvMatrix& actions, std::vector<float>& rewards,
                                          std::vector<float>& dones) {
  Impl& m = *impl_;
  if (actions.rows() != m.spec.count || actions.cols() != sim::Action::kSize)
    throw std::invalid_argument("actions: expected " + std::to_string(m.spec.count) + " x " +
                                std::to_string(sim::Action::kSize) + ", got " +
                                std::to_string(actions.rows()) + " x " +
                                std::to_string(actions.cols()));
  rewards.assign(static_cast<std::size_t>(m.spec.count), 0.0f);
  dones.assign(static_cast<std::size_t>(m.spec.count), 0.0f);
  const std::vector<EnvReward> answers = m.advance(m.every_env(), [&](Impl::Env& env) {
    const Eigen::Index i = &env - m.envs.data();
    sim::Action action;
    for (int k = 0; k < 3; ++k)
      action.displacement[k] =
          sim::KitchenEnv::kMaxDisplacement * std::clamp<double>(actions(i, k), -1.0, 1.0);
    action.gripper = std::clamp<double>(actions(i, 3), -1.0, 1.0);
    env.kitchen.step(action);
  });
  std::vector<EpisodeEnd> ended;
  std::vector<int> restart;
  for (int i = 0; i < m.spec.count; ++i) {
    Impl::Env& env = m.envs[static_cast<std::size_t>(i)];
    const EnvReward& answer = answers[static_cast<std::size_t>(i)];
    if (!m.spec.reward.final_goal_only) env.goal = answer.next_goal;
    rewards[static_cast<std::size_t>(i)] = static_cast<float>(answer.reward);
    env.episode_return += answer.reward;
    if (env.kitchen.steps() >= m.spec.max_steps) {
      ended.push_back(m.episode_end(env));
      dones[static_cast<std::size_t>(i)] = 1.0f;
      restart.push_back(i);
    } else {
      m.write_inputs(i, i);
    }
  }
  if (!restart.empty()) m.start_episodes(restart);
  return ended;
}

}  // namespace uvd::policy
