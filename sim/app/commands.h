#pragma once
/// @file uvd-sim's subcommands; each lives in its own `<name>_command.cpp`.

#include <CLI/CLI.hpp>

namespace uvd::sim {

/// `uvd-sim render`: one frame of a seeded initial state to a PNG file.
void add_render_command(CLI::App& app);
/// `uvd-sim generate`: a dataset of scripted demonstrations (orders x seeds).
void add_generate_command(CLI::App& app);
/// `uvd-sim quality`: decomposition recall against ground-truth completion, with baselines.
void add_quality_command(CLI::App& app);
/// `uvd-sim record`: stream an expert demonstration to uvdd and print its subgoals.
void add_record_command(CLI::App& app);
/// `uvd-sim rollout`: the sim on the bus, stepping with actions from a policy process.
void add_rollout_command(CLI::App& app);
/// `uvd-sim expert`: the scripted expert (the demonstrator) answering a rollout on the bus.
void add_expert_command(CLI::App& app);

}  // namespace uvd::sim
