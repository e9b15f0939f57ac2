#pragma once
/// @file The `uvd` CLI's subcommands; each lives in its own `<name>_command.cpp`.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace uvd::cli {

/// Bad input from the user: printed on stderr, the process exits with code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A command that ran to its end, but not all of its work succeeded (`uvd batch run` with a
/// failed episode): printed on stderr, the process exits with `exit_code`.
struct PartialFailure : std::runtime_error {
  PartialFailure(int code, const std::string& what) : std::runtime_error(what), exit_code(code) {}
  int exit_code;
};

/// Exit code of `uvd batch run` when an episode of its shard failed (its record says why).
inline constexpr int kEpisodesFailedExit = 3;

/// `uvd decompose`: subgoals of one demonstration, offline.
void add_decompose_command(CLI::App& app);
/// `uvd embed`: embeddings of every frame of a video or frames folder.
void add_embed_command(CLI::App& app);
/// `uvd preprocess`: the network inputs a preprocessing preset makes; the preset table.
void add_preprocess_command(CLI::App& app);
/// `uvd synth`: synthetic demonstration embeddings with known subtask ends.
void add_synth_command(CLI::App& app);
/// `uvd stream`: publish a video or frames folder to uvdd as a demo or a live stream.
void add_stream_command(CLI::App& app);
/// `uvd monitor`: live view of every stream of uvdd.
void add_monitor_command(CLI::App& app);
/// `uvd view`: live view of uvdd's streams in the browser.
void add_view_command(CLI::App& app);
/// `uvd tasks list|show|delete|export`: the task library of uvdd.
void add_tasks_command(CLI::App& app);
/// `uvd batch manifest|run|summary`: a whole dataset, in shards.
void add_batch_command(CLI::App& app);
/// `uvd follow`, `uvd reset`, `uvd demo begin|end`: commands for one stream.
void add_control_commands(CLI::App& app);

}  // namespace uvd::cli
