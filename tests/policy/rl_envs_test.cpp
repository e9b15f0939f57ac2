/// @file The environments of `uvd-policy rl`: the ordered pipeline they step the physics with,
/// and that physics threads change nothing in what the environments give (real MuJoCo, EGL and
/// the pixel encoder).

#include "clients/policy/rl_envs.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "clients/policy/ordered_pipeline.h"
#include "daemon/encode/encoder.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

class OrderedPipeline : public ::testing::TestWithParam<int> {};

TEST_P(OrderedPipeline, TakesEveryResultInOrderAfterItsWork) {
  constexpr int kItems = 25;
  std::vector<std::atomic<bool>> worked(kItems);
  std::vector<int> taken;
  run_ordered_pipeline(
      kItems, GetParam(), [&](int k) { worked[static_cast<std::size_t>(k)] = true; },
      [&](int k) {
        EXPECT_TRUE(worked[static_cast<std::size_t>(k)]) << "then(" << k << ") before work";
        taken.push_back(k);
      });
  std::vector<int> expected(kItems);
  for (int k = 0; k < kItems; ++k) expected[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(taken, expected);
}

TEST_P(OrderedPipeline, RethrowsAWorkErrorBeforeTakingThatResult) {
  std::vector<int> taken;
  EXPECT_THROW(run_ordered_pipeline(
                   10, GetParam(),
                   [](int k) {
                     if (k == 4) throw std::runtime_error("physics of environment 4");
                   },
                   [&](int k) { taken.push_back(k); }),
               std::runtime_error);
  EXPECT_EQ(taken, (std::vector<int>{0, 1, 2, 3}));
}

INSTANTIATE_TEST_SUITE_P(Threads, OrderedPipeline, ::testing::Values(0, 1, 3));

TEST(OrderedPipelineInput, RefusesNegativeThreads) {
  EXPECT_THROW(run_ordered_pipeline(
                   1, -1, [](int) {}, [](int) {}),
               std::invalid_argument);
}

// Steps `spec` with a fixed action pattern; returns every step's inputs and rewards.
std::vector<float> roll(const RlEnvSpec& spec, encode::Encoder& encoder, const Embeddings& subgoals,
                        int steps) {
  KitchenEnvs envs(spec, encoder, subgoals);
  std::vector<float> trace, rewards, dones;
  EnvMatrix actions(spec.count, 4);
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < spec.count; ++i)
      for (int k = 0; k < 4; ++k)
        actions(i, k) = static_cast<float>(std::sin(0.7 * t + 1.3 * i + 0.4 * k));
    envs.step(actions, rewards, dones);
    trace.insert(trace.end(), envs.inputs().data(), envs.inputs().data() + envs.inputs().size());
    trace.insert(trace.end(), rewards.begin(), rewards.end());
    trace.insert(trace.end(), dones.begin(), dones.end());
  }
  return trace;
}

TEST(KitchenEnvs, PhysicsThreadsGiveTheSameInputsRewardsAndEnds) {
  auto encoder = encode::make_encoder("pixel");
  RlEnvSpec spec;
  spec.count = 3;
  spec.max_steps = 5;  // 12 steps: two resets per environment
  spec.order = {sim::Subtask::kLightSwitch};
  spec.seed_stream = 11;
  // Two subgoals: embeddings of the first observations of two other episodes.
  RlEnvSpec goal_spec = spec;
  goal_spec.count = 2;
  goal_spec.seed_stream = 99;
  const Embeddings probe = Embeddings::Ones(1, encoder->dim());
  KitchenEnvs goal_envs(goal_spec, *encoder, probe);
  const Embeddings subgoals = goal_envs.inputs().leftCols(encoder->dim());

  spec.physics_threads = 0;
  const std::vector<float> in_turn = roll(spec, *encoder, subgoals, 12);
  spec.physics_threads = 2;
  const std::vector<float> threaded = roll(spec, *encoder, subgoals, 12);
  ASSERT_EQ(in_turn.size(), threaded.size());
  EXPECT_EQ(in_turn, threaded);
  float reward_magnitude = 0;
  for (float v : in_turn) reward_magnitude = std::max(reward_magnitude, std::abs(v));
  EXPECT_GT(reward_magnitude, 0.0f);
}

}  // namespace
}  // namespace uvd::policy
