#include "clients/policy/rl_envs.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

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
    RewardShaper shaper;
    int goal = 0;
    double episode_return = 0;
  };

  Impl(const RlEnvSpec& s, encode::Encoder& e, const Embeddings& goals)
      : spec(s),
        encoder(e),
        subgoals(s.reward.final_goal_only ? Embeddings(goals.bottomRows(1)) : goals) {
    const int dim = encoder.dim();
    const int proprio = static_cast<int>(sim::proprio_fields().size());
    inputs.resize(spec.count, 2 * dim + proprio);
    envs.reserve(static_cast<std::size_t>(spec.count));
    for (int i = 0; i < spec.count; ++i)
      envs.push_back(Env{sim::KitchenEnv{}, {goals, spec.reward}});
    renderer =
        std::make_unique<sim::Renderer>(envs.front().kitchen.model(), spec.width, spec.height);
    for (int i = 0; i < spec.count; ++i) start_episode(i);
  }

  Embedding observe(int i) {
    Env& env = envs[static_cast<std::size_t>(i)];
    auto start = Clock::now();
    const cv::Mat frame = renderer->render(env.kitchen.model(), env.kitchen.data());
    times.render += seconds_since(start);
    start = Clock::now();
    Embedding embedding = encoder.encode_one(proto::decode(proto::wire_image(frame)));
    times.encode += seconds_since(start);
    return embedding;
  }

  void write_inputs(int i, const Embedding& observation) {
    const Env& env = envs[static_cast<std::size_t>(i)];
    const int dim = encoder.dim();
    auto row = inputs.row(i);
    row.segment(0, dim) = observation.transpose();
    row.segment(dim, dim) = subgoals.row(env.goal);
    row.segment(2 * dim, row.size() - 2 * dim) = env.kitchen.proprio().transpose();
  }

  void start_episode(int i) {
    Env& env = envs[static_cast<std::size_t>(i)];
    const auto start = Clock::now();
    env.kitchen.reset(episode_seed(spec.seed_stream, spec.first_episode + started++));
    times.physics += seconds_since(start);
    env.goal = 0;
    env.episode_return = 0;
    env.shaper.reset();
    const Embedding observation = observe(i);
    const auto reward_start = Clock::now();
    env.shaper.step(observation, env.goal);  // the first observation: no progress term
    times.reward += seconds_since(reward_start);
    write_inputs(i, observation);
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
  std::vector<Env> envs;
  std::unique_ptr<sim::Renderer> renderer;
  EnvMatrix inputs;
  std::uint64_t started = 0;
  EnvTimes times;
};

KitchenEnvs::KitchenEnvs(const RlEnvSpec& spec, encode::Encoder& encoder,
                         const Embeddings& subgoals) {
  check(spec, subgoals, encoder);
  impl_ = std::make_unique<Impl>(spec, encoder, subgoals);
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
  const int last_goal = static_cast<int>(m.subgoals.rows()) - 1;
  std::vector<EpisodeEnd> ended;
  for (int i = 0; i < m.spec.count; ++i) {
    Impl::Env& env = m.envs[static_cast<std::size_t>(i)];
    sim::Action action;
    for (int k = 0; k < 3; ++k)
      action.displacement[k] =
          sim::KitchenEnv::kMaxDisplacement * std::clamp<double>(actions(i, k), -1.0, 1.0);
    action.gripper = std::clamp<double>(actions(i, 3), -1.0, 1.0);
    auto start = Clock::now();
    env.kitchen.step(action);
    m.times.physics += seconds_since(start);
    const Embedding observation = m.observe(i);
    start = Clock::now();
    const RewardTerms terms = env.shaper.step(observation, env.goal);
    m.times.reward += seconds_since(start);
    if (terms.normalized_distance < m.spec.reward.epsilon && env.goal < last_goal) ++env.goal;
    rewards[static_cast<std::size_t>(i)] = static_cast<float>(terms.total);
    env.episode_return += terms.total;
    if (env.kitchen.steps() >= m.spec.max_steps) {
      ended.push_back(m.episode_end(env));
      dones[static_cast<std::size_t>(i)] = 1.0f;
      m.start_episode(i);
    } else {
      m.write_inputs(i, observation);
    }
  }
  return ended;
}

}  // namespace uvd::policy
