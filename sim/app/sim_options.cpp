#include "sim/app/sim_options.h"

#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "proto_lcm/lcm_url.h"

namespace uvd::sim {
namespace {

template <typename T>
std::string to_text(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

template <>
std::string to_text(const std::string& value) {
  return "\"" + value + "\"";
}

template <>
std::string to_text(const bool& value) {
  return value ? "true" : "false";
}

template <typename T>
SimOption number(std::string name, T SimConfig::*member, T value, T lo, T hi, std::string doc) {
  SimOption o;
  o.name = name;
  o.doc = doc;
  o.bounds = "[" + to_text(lo) + ", " + to_text(hi) + "]";
  o.set_default = [member, value](SimConfig& c) { c.*member = value; };
  o.add_to = [name, member, value, lo, hi, doc](CLI::App& app, SimConfig& c) {
    app.add_option("--" + name, c.*member, doc)->default_val(value)->check(CLI::Range(lo, hi));
  };
  o.format_value = [member](const SimConfig& c) { return to_text(c.*member); };
  return o;
}

SimOption text(std::string name, std::string SimConfig::*member, std::string value,
               std::string bounds, std::string doc) {
  SimOption o;
  o.name = name;
  o.doc = doc;
  o.bounds = bounds;
  o.set_default = [member, value](SimConfig& c) { c.*member = value; };
  o.add_to = [name, member, value, doc](CLI::App& app, SimConfig& c) {
    app.add_option("--" + name, c.*member, doc)->default_val(value);
  };
  o.format_value = [member](const SimConfig& c) { return to_text(c.*member); };
  return o;
}

SimOption flag(std::string name, bool SimConfig::*member, std::string doc) {
  SimOption o;
  o.name = name;
  o.doc = doc;
  o.bounds = "flag";
  o.set_default = [member](SimConfig& c) { c.*member = false; };
  o.add_to = [name, member, doc](CLI::App& app, SimConfig& c) {
    app.add_flag("--" + name, c.*member, doc);
  };
  o.format_value = [member](const SimConfig& c) { return to_text(c.*member); };
  return o;
}

const std::string kDefaultOrder = "microwave,kettle,bottom_burner,light_switch";

}  // namespace

const std::vector<SimOption>& sim_option_table() {
  using C = SimConfig;
  static const std::vector<SimOption> table = {
      text("order", &C::order, kDefaultOrder, "subtask names",
           "Task order: comma-separated subtasks (microwave, kettle, bottom_burner, top_burner, "
           "light_switch, slide_cabinet, hinge_cabinet)"),
      text("tasks", &C::tasks, kDefaultOrder, "subtask names",
           "Task set: every permutation of it is used in turn"),
      number<std::uint64_t>("seed", &C::seed, 0, 0, UINT64_MAX / 2,
                            "Seed of the first episode (initial state and expert noise)"),
      number("seeds", &C::seeds, 2, 1, 10000, "Episodes per task order"),
      number("episodes", &C::episodes, 24, 1, 10000, "Demonstrations to generate and score"),
      number("width", &C::width, 224, 16, 1024, "Camera image width (pixels)"),
      number("height", &C::height, 224, 16, 1024, "Camera image height (pixels)"),
      number("max-steps", &C::max_steps, 900, 10, 100000, "Control steps per episode at most"),
      text("out", &C::out, "", "path", "Output folder (or .png file for render)"),
      text("format", &C::format, "png", "png|mp4", "Frames on disk: PNG files or one MP4"),
      text("encoder", &C::encoder, "pixel", "pixel|onnx:PATH", "Frozen visual encoder"),
      number("tolerance", &C::tolerance, 5, 0, 100,
             "A subgoal hits a completion within +- this many control steps"),
      number("min-interval", &C::min_interval, 18, 1, 10000,
             "Decomposition: minimal frames between subgoals"),
      number("gamma", &C::gamma, 0.08, 1e-6, 100.0, "Decomposition: RBF bandwidth (1/frame^2)"),
      text("json", &C::json, "", "path|-", "Also write the result as JSON ('-' = stdout)"),
      text("lcm-url", &C::lcm_url, proto::default_lcm_url(), "LCM URL",
           "LCM provider URL (keep ttl=0 on one host)"),
      text("prefix", &C::prefix, "UVD_", "channel prefix", "uvdd's channel prefix"),
      text("stream", &C::stream, "sim0", "stream id", "Stream id of the camera towards uvdd"),
      text("episode", &C::episode, "", "id",
           "Episode id (a recorded demo's task id); empty = "
           "derived from the order and seed"),
      text("task", &C::task, "", "task id",
           "Task the rollout follows (the id `uvd-sim record` printed)"),
      number("action-timeout-ms", &C::action_timeout_ms, 1000, 1, 60000,
             "Rollout: hold still if no action arrives within this time (counted)"),
      number("goal-timeout-ms", &C::goal_timeout_ms, 3000, 1, 60000,
             "Wait this long for the daemon's goal or subgoals"),
      text("report", &C::report, "", "folder", "Write a report folder here (empty = none)"),
      number("rate", &C::rate, 15.0, 0.0, 1000.0,
             "Control steps per second on the bus (0 = as fast as the loop goes)"),
      flag("quiet", &C::quiet, "No progress bar, fewer lines"),
  };
  return table;
}

SimConfig default_sim_config() {
  SimConfig config;
  for (const SimOption& o : sim_option_table()) o.set_default(config);
  return config;
}

namespace {

const SimOption& find(const std::string& name) {
  for (const SimOption& o : sim_option_table()) {
    if (o.name == name) return o;
  }
  throw std::logic_error("uvd-sim: option '" + name + "' is not in the table");
}

}  // namespace

void add_sim_options(CLI::App& command, SimConfig& config, const std::vector<std::string>& names) {
  for (const std::string& name : names) find(name).add_to(command, config);
  command.add_flag("--print-config", "Print the effective configuration and exit");
}

bool print_config_requested(const CLI::App& command, const SimConfig& config,
                            const std::vector<std::string>& names) {
  if (command.count("--print-config") == 0) return false;
  for (const std::string& name : names) {
    const SimOption& o = find(name);
    std::cout << "# " << o.doc << " " << o.bounds << "\n"
              << o.name << " = " << o.format_value(config) << "\n";
  }
  return true;
}

void add_sim_command(CLI::App& app, const std::string& name, const std::string& description,
                     const std::vector<std::string>& options, void (*run)(const SimConfig&)) {
  auto config = std::make_shared<SimConfig>(default_sim_config());
  CLI::App* command = app.add_subcommand(name, description);
  add_sim_options(*command, *config, options);
  command->callback([command, config, options, run] {
    if (!print_config_requested(*command, *config, options)) run(*config);
  });
}

}  // namespace uvd::sim
