/// @file The CI short version of the policy evaluation: a policy trained (GCBC, final-frame
/// goals) on a few human-timed demonstrations of one subtask, written to disk like
/// `uvd-sim generate` does and read back, completes it in most rollouts from new initial states;
/// an untrained policy does not. Prints train time and per-action inference latency.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"
#include "clients/policy/rollout.h"
#include "clients/policy/trainer.h"
#include "sim/dataset_writer.h"
#include "sim/episode.h"

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;

constexpr sim::Subtask kSubtask = sim::Subtask::kLightSwitch;
constexpr int kDemos = 12;
constexpr int kRollouts = 6;
constexpr int kImageSide = 96;
constexpr int kMaxSteps = 150;

double percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * (values.size() - 1))];
}

int successes(sim::KitchenEnv& env, sim::Renderer& renderer, encode::Encoder& encoder,
              Policy& policy, const RelayGoals& goals, std::vector<double>* latency_ms) {
  int count = 0;
  for (int k = 0; k < kRollouts; ++k) {
    RolloutSpec spec;
    spec.order = {kSubtask};
    spec.seed = 90000 + k;  // initial states no demonstration started from
    spec.max_steps = kMaxSteps;
    const RolloutResult r = rollout_policy(env, renderer, encoder, policy, goals, spec);
    count += r.success ? 1 : 0;
    if (latency_ms) latency_ms->insert(latency_ms->end(), r.policy_ms.begin(), r.policy_ms.end());
  }
  return count;
}

TEST(PolicyLearns, TrainedOnAFewDemosCompletesTheSubtaskFromNewStatesUntrainedDoesNot) {
  const fs::path dir = fs::temp_directory_path() / ("uvd_policy_data_" + std::to_string(getpid()));
  sim::KitchenEnv env;
  sim::Renderer renderer(env.model(), kImageSide, kImageSide);
  nlohmann::json index = nlohmann::json::array();
  for (int i = 0; i < kDemos; ++i) {
    sim::EpisodeSpec spec;
    spec.order = {kSubtask};
    spec.seed = 1000 + i;
    spec.expert = sim::ExpertParams::with_timing(sim::ExpertTiming::kHuman);
    const sim::Episode episode = sim::run_expert_episode(env, renderer, spec);
    ASSERT_TRUE(episode.success()) << "expert failed on seed " << spec.seed;
    const std::string folder = "episode_" + std::to_string(i);
    sim::write_episode(episode, (dir / folder).string(), sim::VideoFormat::kPng);
    index.push_back({{"folder", folder}});
  }
  std::ofstream(dir / "index.json") << index.dump();

  auto encoder = encode::make_encoder("pixel");
  const std::vector<Demo> demos = load_dataset(dir.string(), *encoder);
  ASSERT_EQ(static_cast<int>(demos.size()), kDemos);
  const LabelMethod final_goal{LabelKind::kFinal, 0};
  const TrainingSet data = make_training_set(demos, final_goal, {}, 0);
  const PolicyDims dims{encoder->dim(), static_cast<int>(data.proprio.cols()),
                        static_cast<int>(data.actions.cols())};
  set_torch_threads(2);

  Policy trained(dims, 1);
  TrainOptions options;
  options.steps = 400;
  options.batch_size = 256;
  const TrainResult result = train_policy(trained, data, options);
  const double first = result.losses.front(), last = result.losses.back();
  std::printf("trained on %d frames: loss %.4f -> %.4f in %.1f s (%d steps x batch %d)\n",
              data.size(), first, last, result.seconds, options.steps, options.batch_size);
  EXPECT_LT(last, 0.3 * first);

  // Conditioned (GCBC) on the final frame of a demonstration, as an evaluation would be.
  const Demo& conditioning = demos.front();
  const RelayGoals goals =
      relay_goals(conditioning.embeddings, demo_subgoals(conditioning, final_goal, {}, 0));
  std::vector<double> latency;
  const int trained_successes = successes(env, renderer, *encoder, trained, goals, &latency);
  Policy untrained(dims, 1);
  const int untrained_successes = successes(env, renderer, *encoder, untrained, goals, nullptr);
  std::printf(
      "%s from %d new initial states: trained %d, untrained %d; policy forward p50 %.2f ms, "
      "p99 %.2f ms over %zu actions\n",
      sim::subtask_name(kSubtask).c_str(), kRollouts, trained_successes, untrained_successes,
      percentile(latency, 0.5), percentile(latency, 0.99), latency.size());
  EXPECT_GE(trained_successes, (2 * kRollouts + 2) / 3);  // most: at least 4 of 6
  EXPECT_LE(untrained_successes, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace uvd::policy
