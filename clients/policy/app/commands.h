#pragma once
/// @file The subcommands of `uvd-policy` (and `run` as the whole of `uvd-policy-run`).

#include <CLI/CLI.hpp>

namespace uvd::policy {

/// `uvd-policy train`: goal-conditioned behaviour cloning on a `uvd-sim generate` dataset.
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

}  // namespace uvd::policy
