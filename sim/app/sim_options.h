#pragma once
/// @file uvd-sim's configuration: one table (name, default, bounds, doc; daemon/options) drives
/// the flags of every subcommand, --help, validation, --config and --print-config.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/options/option.h"

namespace uvd::sim {

/// Every option of every uvd-sim subcommand (each subcommand declares the ones it uses).
struct SimConfig {
  std::string order;          ///< Task order, comma-separated subtask names.
  std::string tasks;          ///< Task set whose permutations `generate`/`quality` cycle through.
  std::uint64_t seed = 0;     ///< Seed of the (first) episode.
  int seeds = 0;              ///< Episodes per order (`generate`).
  int episodes = 0;           ///< Demonstrations to score (`quality`).
  int width = 0;              ///< Camera image width.
  int height = 0;             ///< Camera image height.
  int max_steps = 0;          ///< Hard cap on control steps per episode.
  std::string timing;         ///< Expert timing: human | regular.
  std::string out;            ///< Output folder or file.
  std::string format;         ///< Video format on disk: png | mp4.
  std::string encoder;        ///< Encoder spec for `quality`: pixel | onnx:PATH.
  int tolerance = 0;          ///< +- control steps for a subgoal to hit a completion.
  int min_interval = 0;       ///< Decomposition: minimal frames between subgoals.
  double gamma = 0;           ///< Decomposition: RBF bandwidth.
  int window = 0;             ///< Decomposition: look-back window (0 = none).
  bool normalize = false;     ///< Decomposition: normalise each distance curve.
  std::string json;           ///< Also write the result as JSON to this file ('-' = stdout).
  std::string lcm_url;        ///< LCM URL.
  std::string prefix;         ///< uvdd channel prefix.
  std::string stream;         ///< Stream id towards uvdd.
  std::string episode;        ///< Episode id (= task id of a recorded demo); empty = derived.
  std::string task;           ///< Task id a rollout follows.
  int action_timeout_ms = 0;  ///< Rollout: wait this long for an action, then hold still.
  int goal_timeout_ms = 0;    ///< Rollout: wait this long for the daemon's goal.
  std::string report;         ///< Rollout: write a report folder here (empty = none).
  double rate = 0;            ///< Control steps per second on the bus (0 = as fast as possible).
  bool quiet = false;         ///< No progress bar, fewer lines.
  bool one_order = false;     ///< generate: --tasks is the one order (no permutations).
  double dart_noise = 0;      ///< generate: DART noise on the executed displacement (m).
  bool clips = false;         ///< generate: single-subtask clips from varied scenes.
  bool force = false;         ///< generate: replace a dataset already in --out.
};

/// Every option, in --help order.
const options::OptionTable<SimConfig>& sim_option_table();

/// A config with every option at its default.
SimConfig default_sim_config();

/// The decomposition parameters of `config` (min-interval, gamma, window, normalize).
DecomposeParams decompose_params(const SimConfig& config);

/// Declares subcommand `name` with the named options of the table plus --config FILE and
/// --print-config; it runs `run` on the effective config unless --print-config was asked for.
/// Throws std::logic_error for a name not in the table.
void add_sim_command(CLI::App& app, const std::string& name, const std::string& description,
                     const std::vector<std::string>& options, void (*run)(const SimConfig&));

}  // namespace uvd::sim
