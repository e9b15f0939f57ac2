/// @file The option table of uvd-sim and the subcommands it declares.

#include "sim/app/sim_options.h"

#include <cstdint>
#include <iostream>
#include <memory>

#include "daemon/options/decompose_options.h"
#include "daemon/options/option_table.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/lcm_url.h"

namespace uvd::sim {
namespace {

const std::string kDefaultOrder = "microwave,kettle,bottom_burner,light_switch";

constexpr options::DecomposeFields<SimConfig> kDecomposeFields{
    &SimConfig::min_interval, &SimConfig::gamma, &SimConfig::window, &SimConfig::normalize};

options::OptionTable<SimConfig> build_table() {
  using C = SimConfig;
  using options::choice;
  using options::flag;
  using options::number;
  using options::text;
  return options::join_tables<SimConfig>({
      {
          text("order", &C::order, kDefaultOrder, "subtask names",
               "Task order: comma-separated subtasks (microwave, kettle, bottom_burner, "
               "top_burner, light_switch, slide_cabinet, hinge_cabinet)"),
          text("tasks", &C::tasks, kDefaultOrder, "subtask names",
               "Task set: every permutation of it is used in turn"),
          number("seed", &C::seed, 0, 0, UINT64_MAX / 2,
                 "Seed of the first episode (initial state and expert noise)"),
          number("seeds", &C::seeds, 2, 1, 10000,
                 "Episodes per task order (--clips: clips in all)"),
          number("episodes", &C::episodes, 24, 1, 10000, "Demonstrations to generate and score"),
          number("width", &C::width, 224, 16, 1024, "Camera image width (pixels)"),
          number("height", &C::height, 224, 16, 1024, "Camera image height (pixels)"),
          number("max-steps", &C::max_steps, 900, 10, 100000, "Control steps per episode at most"),
          choice("timing", &C::timing, "human", {"human", "regular"},
                 "Expert timing: human (speed per movement, pauses, hesitation) or regular"),
          text("out", &C::out, "", "path",
               "Output folder (render: a .png/.jpg file, or a folder to get kitchen_seedN.png, N = "
               "--seed)"),
          choice("format", &C::format, "png", {"png", "mp4"},
                 "Frames on disk: PNG files or one MP4"),
          text("encoder", &C::encoder, "kitchen", "pixel|kitchen|onnx:PATH|torchscript:PATH",
               "Frozen visual encoder (kitchen: the shipped progress encoder)"),
          number("tolerance", &C::tolerance, 5, 0, 100,
                 "A subgoal hits a completion within +- this many control steps"),
      },
      options::decompose_options(kDecomposeFields),
      {
          text("json", &C::json, "", "path|-", "Also write the result as JSON ('-' = stdout)"),
          text("lcm-url", &C::lcm_url, proto::default_lcm_url(), "LCM URL",
               "LCM provider URL (keep ttl=0 on one host)"),
          text("prefix", &C::prefix, proto::kDefaultPrefix, "channel prefix",
               "uvdd's channel prefix"),
          text("stream", &C::stream, "sim0", "stream id", "Stream id of the camera towards uvdd"),
          text("episode", &C::episode, "", "id",
               "Episode id (a recorded demo's task id); empty = derived from the order and seed"),
          text("task", &C::task, "", "task id",
               "Task the rollout follows (the id `uvd-sim record` printed)"),
          number("action-timeout-ms", &C::action_timeout_ms, 1000, 1, 60000,
                 "Rollout: hold still if no action arrives within this time (counted)"),
          number("goal-timeout-ms", &C::goal_timeout_ms, 3000, 1, 60000,
                 "Wait this long for the daemon's goal or subgoals"),
          text("report", &C::report, "", "folder", "Write a report folder here (empty = none)"),
          number("rate", &C::rate, 15.0, 0.0, 1000.0,
                 "Control steps per second on the bus (0 = as fast as the loop goes)"),
          flag("quiet", &C::quiet, false, "No progress bar, fewer lines"),
          number("dart-noise", &C::dart_noise, 0.0, 0.0, 0.05,
                 "DART: Gaussian noise (m, per axis) added to the executed displacement; the "
                 "recorded action stays the expert's (0 = none)"),
          flag("one-order", &C::one_order, false,
               "Every episode does --tasks in the order given (no permutations)"),
          flag("clips", &C::clips, false,
               "Single-skill clips: episode i films only subtask i mod |--tasks|; each other part "
               "of --tasks is already done with probability 1/2, and half the clips start where "
               "another skill, done off camera, left the robot (unlabeled video for training an "
               "encoder)"),
          flag("force", &C::force, false,
               "Replace a dataset already in --out (its index.json and episode_* folders are "
               "removed first); without it, generate refuses to write over one"),
      },
  });
}

}  // namespace

const options::OptionTable<SimConfig>& sim_option_table() {
  static const options::OptionTable<SimConfig> table = build_table();
  return table;
}

SimConfig default_sim_config() { return options::default_config(sim_option_table()); }

DecomposeParams decompose_params(const SimConfig& config) {
  return options::decompose_params(config, kDecomposeFields);
}

void add_sim_command(CLI::App& app, const std::string& name, const std::string& description,
                     const std::vector<std::string>& names, void (*run)(const SimConfig&)) {
  auto config = std::make_shared<SimConfig>(default_sim_config());
  const options::OptionTable<SimConfig> table = options::select_options(sim_option_table(), names);
  CLI::App* command = app.add_subcommand(name, description);
  options::add_options(*command, *config, table);
  options::add_config_file_options(*command);
  command->callback([command, config, table, name, run] {
    options::apply_config_file(*command);
    if (options::print_config_requested(*command)) {
      std::cout << options::format_config("uvd-sim " + name, table, *config);
    } else {
      run(*config);
    }
  });
}

}  // namespace uvd::sim
