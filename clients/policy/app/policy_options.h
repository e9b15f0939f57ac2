#pragma once
/// @file uvd-policy's configuration: one table (name, default, bounds, doc; daemon/options) drives
/// the flags of every subcommand, --help, validation, --config and --print-config.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "clients/policy/ppo_params.h"
#include "clients/policy/trainer.h"
#include "daemon/core/decompose.h"
#include "daemon/core/goal_relay.h"
#include "daemon/options/option.h"

namespace uvd::policy {

/// Every option of every uvd-policy subcommand (each subcommand declares the ones it uses).
struct PolicyConfig {
  std::string data;             ///< Dataset folder (clients/policy/dataset_folder.h).
  std::string out;              ///< Model folder `train` writes.
  std::string model;            ///< Model folder `train` wrote.
  std::string labels;           ///< Goal labels for training.
  std::string goals;            ///< Subgoals `evaluate` relays (empty = the model's labels).
  std::string encoder;          ///< Frozen encoder spec: pixel | onnx:PATH | torchscript:PATH.
  std::string subgoal_encoder;  ///< Encoder UVD decomposes (empty: encoder / the model's).
  int steps = 0;                ///< Optimiser steps.
  int batch_size = 0;           ///< Samples per step.
  double learning_rate = 0;     ///< Initial AdamW learning rate.
  double weight_decay = 0;      ///< AdamW weight decay.
  double max_grad_norm = 0;     ///< Gradient norm clipping.
  double drop_idle = 0;         ///< Leave out idle steps shorter than this (m).
  int input_dim = 0;            ///< PCA input width of the policy (0 = none).
  std::string proprio_ignore;   ///< Proprioception entries the policy does not see (names/indices).
  int grasp_weight = 1;         ///< Frames where the gripper closes drawn this many x as often.
  int grasp_lead = 0;           ///< Each grasp labelled this many frames earlier.
  std::uint64_t seed = 0;       ///< train: weights, batches, labels; evaluate: first initial state.
  int min_interval = 0;         ///< Decomposition: minimal frames between subgoals.
  double gamma = 0;             ///< Decomposition: RBF bandwidth.
  int window = 0;               ///< Decomposition: look-back window (0 = none).
  bool normalize = false;       ///< Decomposition: normalise each distance curve.
  int rollouts = 0;             ///< Rollouts per conditioning demo (table: per order).
  std::string start;            ///< evaluate: rollouts start from "new" states or the "demo"'s.
  int new_start_rollouts = 0;   ///< table: rollouts per order from new initial states.
  double dart_noise = 0;        ///< table: DART noise of the training demonstrations (m).
  int max_steps = 0;            ///< Step limit per rollout.
  double epsilon = 0;           ///< Goal relay: normalised distance threshold.
  int delta = 0;                ///< Goal relay: budget tolerance (steps).
  int threads = 0;              ///< Torch intra-op threads (0 = one per core).
  std::string json;             ///< Also write the result as JSON here.
  std::string lcm_url;          ///< LCM URL.
  std::string prefix;           ///< uvdd channel prefix.
  std::string stream;           ///< Stream whose observations and goals the policy follows.
  int goal_timeout_ms = 0;      ///< run: wait this long for a goal or the task's subgoals.
  std::int64_t max_actions = 0;  ///< run: stop after this many actions (0 = until a signal).
  bool quiet = false;            ///< No progress bars, fewer lines.
  std::string tasks;             ///< table: the task set (every order of it is a task).
  std::string methods;           ///< table: label methods, comma-separated (the rows).
  int partitions = 0;            ///< table: partition seeds.
  int held_out = 0;              ///< table: out-of-domain orders per partition.
  int demos_per_order = 0;       ///< table: training demonstrations per training order.
  int width = 0;                 ///< table: camera image width.
  int height = 0;                ///< table: camera image height.
  std::string timing;            ///< table: the demonstrator's timing (human|regular).
  int cell = -1;                 ///< table: run only this cell (-1 = all).
  bool summarize = false;        ///< table: make the table of the cells' files.
  bool list_cells = false;       ///< table: list the cells and exit.
  std::string task_demo;         ///< rl: the task's demonstration (an episode folder).
  std::string reward;            ///< rl: uvd | final.
  int envs = 0;                  ///< rl: in-process environments.
  int env_threads = 0;           ///< rl: threads stepping the environments' physics.
  std::string reward_source;     ///< rl: process | bus.
  std::string reward_trace;      ///< rl: write every training observation's reward here (CSV).
  std::int64_t env_steps = 0;    ///< rl: environment steps in all.
  int rollout_steps = 0;         ///< rl: steps per environment between updates.
  int epochs = 0;                ///< rl: PPO epochs per update.
  int minibatches = 0;           ///< rl: minibatches per epoch.
  double discount = 0;           ///< rl: discount of the return.
  double gae_lambda = 0;         ///< rl: GAE lambda.
  double clip = 0;               ///< rl: ratio clipping.
  double value_coef = 0;         ///< rl: weight of the value loss.
  double entropy_coef = 0;       ///< rl: weight of the entropy bonus.
  int hidden = 0;                ///< rl: hidden width of actor and critic.
  int eval_episodes = 0;         ///< rl: greedy evaluation episodes.
  int checkpoint_every = 0;      ///< rl: updates between checkpoints.
  bool resume = false;           ///< rl: go on from OUT/checkpoint.
};

/// Every option, in --help order (a subcommand may give an option its own default: see
/// add_policy_command).
const options::OptionTable<PolicyConfig>& policy_option_table();

/// The options of subcommand `command` ("train", "evaluate", "run"), in --help order, with that
/// subcommand's defaults. Throws std::logic_error for an unknown command.
options::OptionTable<PolicyConfig> policy_command_options(const std::string& command);

/// The decomposition parameters of `config` (min-interval, gamma, window, normalize).
DecomposeParams decompose_params(const PolicyConfig& config);
/// The optimisation settings of `config` (steps, batch size, lr, weight decay, clipping, seed,
/// idle steps, input width), except proprio_ignore (see proprio_entries(): it needs the sim's
/// names, which the robot-side programs do not link).
TrainOptions train_options(const PolicyConfig& config);
/// PPO's hyperparameters of `config` (rl: lr, discount, gae-lambda, clip, epochs, minibatches,
/// value-coef, entropy-coef, max-grad-norm, hidden, rollout-steps).
PpoParams ppo_params(const PolicyConfig& config);
/// The goal relay settings of `config` (epsilon, delta; budgeted, as uvdd by default).
RelayParams relay_params(const PolicyConfig& config);

/// Throws std::invalid_argument "--NAME: required" if `value` is empty (text options have no
/// "required" of their own: a config file may supply them).
void require(const std::string& value, const std::string& name);

/// Declares subcommand `command` (see policy_command_options) plus --config FILE and
/// --print-config; it runs `run` on the effective config unless --print-config was asked for.
void add_policy_command(CLI::App& app, const std::string& command, const std::string& description,
                        void (*run)(const PolicyConfig&));
/// As add_policy_command, but declares the options of `command` on `app` itself (a program
/// that is that one command); --print-config prints the same file as `uvd-policy COMMAND`.
void add_policy_options(CLI::App& app, const std::string& command,
                        void (*run)(const PolicyConfig&));

}  // namespace uvd::policy
