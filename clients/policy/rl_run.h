#pragma once
/// @file Reinforcement learning in the kitchen: PPO (clients/policy/ppo.h) on N in-process
/// environments (clients/policy/rl_envs.h) with the UVD reward of one task demonstration, and the
/// greedy evaluation that reports what a network does from fixed initial states.

#include <cstdint>
#include <functional>
#include <vector>

#include "clients/policy/ppo.h"
#include "clients/policy/rl_envs.h"

namespace uvd::policy {

/// One training run.
struct RlSpec {
  PpoParams ppo;               ///< Hyperparameters.
  RlEnvSpec env;               ///< The environments (seed_stream: the training episodes).
  std::int64_t env_steps = 0;  ///< Environment steps in all (rounded up to whole rollouts).
  bool anneal_lr = true;       ///< Learning rate decays linearly to 0 over env_steps.
};

/// Throws std::invalid_argument naming the offending field.
void validate(const RlSpec& spec);

/// Episodes that ended during one rollout, summarised (ground truth: report only).
struct CurvePoint {
  std::int64_t env_steps = 0;  ///< Environment steps done at the end of the rollout.
  int episodes = 0;            ///< Episodes that ended in it.
  double episode_return = 0;   ///< Their mean return (unscaled reward).
  double success = 0;          ///< Their success rate.
  double completion = 0;       ///< Their mean completion.
};

/// Where a run is (what a checkpoint stores beside the agent).
struct RlProgress {
  std::int64_t env_steps = 0;     ///< Environment steps done.
  int updates = 0;                ///< PPO updates done.
  std::uint64_t episodes = 0;     ///< Training episodes started (their seeds go on from here).
  double seconds = 0;             ///< Wall time of training so far.
  double cpu_seconds = 0;         ///< CPU time of the process (all threads) while training.
  std::vector<CurvePoint> curve;  ///< One point per rollout with an episode end.
  EnvTimes env_times;             ///< Physics, render, encoder, reward.
  double act_seconds = 0;         ///< The networks' forward passes while collecting.
  double update_seconds = 0;      ///< The PPO updates.
  PpoUpdateStats last_update;     ///< Losses of the last update.
};

/// Called after each update (the caller shows progress and writes checkpoints there).
using RlUpdateDone = std::function<void(const RlProgress& progress)>;

/// Trains `agent` from `progress` (fresh or read from a checkpoint) until spec.env_steps, in
/// environments of its own whose first episode is progress.episodes, rewarded by
/// `reward_source` (null: in process). Calls `done` after every update.
void train_ppo(PpoAgent& agent, const RlSpec& spec, encode::Encoder& encoder,
               const Embeddings& subgoals, RlProgress& progress, const RlUpdateDone& done,
               EnvRewards* reward_source = nullptr);

/// A greedy evaluation: the mean action, every episode from its own fixed seed.
struct RlEvaluation {
  int episodes = 0;           ///< Episodes run.
  double episode_return = 0;  ///< Mean return.
  double success = 0;         ///< Success rate.
  double completion = 0;      ///< Mean completion.
};

/// Runs `episodes` greedy episodes of `env` (count and seed_stream replaced: one environment per
/// episode, the evaluation's own seed stream, the same for every call), rewarded in process.
RlEvaluation evaluate_greedy(PpoAgent& agent, RlEnvSpec env, int episodes, encode::Encoder& encoder,
                             const Embeddings& subgoals);

}  // namespace uvd::policy
