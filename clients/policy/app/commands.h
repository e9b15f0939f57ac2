#pragma once
/// @file The subcommands of `uvd-policy` (and `run` as the whole of `uvd-policy-run`).

#include <CLI/CLI.hpp>

namespace uvd::policy {

/// `uvd-policy train`: goal-conditioned behaviour cloning on a dataset (a lab's own or
/// `uvd-sim generate`'s).
void add_train_command(CLI::App& app);
/// `uvd-policy evaluate`: in-process rollouts conditioned on a dataset's demonstrations.
void add_evaluate_command(CLI::App& app);
/// `uvd-policy run`: the policy as a process on the bus, answering a rollout's observations.
void add_run_command(CLI::App& app);
/// The options of `run` declared on `app` itself: the lean `uvd-policy-run`, which takes them
/// without a subcommand.
void add_run_options(CLI::App& app);

/// `uvd-policy table`: the paper's Table I (in-domain / out-of-domain) in the kitchen.
void add_table_command(CLI::App& app);

/// `uvd-policy rl`: PPO in the kitchen with the UVD reward of one task demonstration.
void add_rl_command(CLI::App& app);

/// `uvd-policy dataset check DIR` and `dataset import`: datasets of a lab's own.
void add_dataset_command(CLI::App& app);

/// Thrown by a subcommand that has printed its outcome, to end uvd-policy with `code`.
struct ExitStatus {
  int code = 0;
};

/// Exit code of `uvd-policy dataset check` when it found a problem (0: clean; 2: bad usage,
/// such as DIR not being a folder; 1: an unexpected error).
inline constexpr int kDatasetProblemsExit = 3;

}  // namespace uvd::policy
