/// @file The option table of uvdd and everything it drives.

#include "daemon/uvdd/config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "daemon/uvdd/ids.h"
#include "proto_lcm/lcm_url.h"
#include "proto_lcm/modes.h"

namespace uvd::uvdd {
namespace {

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

template <typename T>
OptionSpec number(std::string name, T Config::*field, T def, T lo, T hi, std::string doc) {
  OptionSpec spec;
  spec.name = name;
  spec.doc = std::move(doc);
  spec.bounds = fmt::format("[{}, {}]", lo, hi);
  spec.set_default = [field, def](Config& c) { c.*field = def; };
  spec.add_to = [name, field, lo, hi, doc = spec.doc](CLI::App& app, Config& c) {
    app.add_option("--" + name, c.*field, doc)->check(CLI::Range(lo, hi))->capture_default_str();
  };
  spec.format_value = [field](const Config& c) { return fmt::format("{}", c.*field); };
  return spec;
}

OptionSpec text(std::string name, std::string Config::*field, std::string def,
                std::vector<std::string> choices, std::string doc) {
  OptionSpec spec;
  spec.name = name;
  spec.doc = std::move(doc);
  spec.bounds = choices.empty() ? "any text" : fmt::format("{}", fmt::join(choices, "|"));
  spec.set_default = [field, def](Config& c) { c.*field = def; };
  spec.add_to = [name, field, choices, doc = spec.doc](CLI::App& app, Config& c) {
    CLI::Option* option = app.add_option("--" + name, c.*field, doc)->capture_default_str();
    if (!choices.empty()) option->check(CLI::IsMember(choices));
  };
  spec.format_value = [field](const Config& c) { return toml_string(c.*field); };
  return spec;
}

OptionSpec flag(std::string name, bool Config::*field, bool def, std::string doc) {
  OptionSpec spec;
  spec.name = name;
  spec.doc = std::move(doc);
  spec.bounds = "true|false";
  spec.set_default = [field, def](Config& c) { c.*field = def; };
  spec.add_to = [name, field, doc = spec.doc](CLI::App& app, Config& c) {
    app.add_flag("--" + name, c.*field, doc)->capture_default_str();
  };
  spec.format_value = [field](const Config& c) { return c.*field ? "true" : "false"; };
  return spec;
}

OptionSpec bot_core_list() {
  OptionSpec spec;
  spec.name = "bot-core";
  spec.doc = "bot_core.image_t channel served as a live stream, CHANNEL=STREAM (repeatable)";
  spec.bounds = "CHANNEL=STREAM";
  spec.set_default = [](Config& c) { c.bot_core.clear(); };
  spec.add_to = [doc = spec.doc](CLI::App& app, Config& c) {
    app.add_option("--bot-core", c.bot_core, doc)
        ->check(
            [](const std::string& v) {
              try {
                parse_bot_core_mapping(v);
                return std::string();
              } catch (const std::invalid_argument& e) {
                return std::string(e.what());
              }
            },
            "CHANNEL=STREAM");
  };
  spec.format_value = [](const Config& c) {
    std::vector<std::string> quoted;
    for (const auto& m : c.bot_core) quoted.push_back(toml_string(m));
    return fmt::format("[{}]", fmt::join(quoted, ", "));
  };
  return spec;
}

std::vector<OptionSpec> build_table() {
  using C = Config;
  return {
      text("lcm-url", &C::lcm_url, proto::default_lcm_url(), {},
           "LCM provider URL (ttl=0 keeps traffic on this host)"),
      text("prefix", &C::prefix, "UVD_", {},
           "prefix of every channel name, so deployments can share a network"),
      text("data-dir", &C::data_dir, "uvd-data", {},
           "task library root; tasks live in DATA_DIR/tasks and survive restarts"),
      text("encoder", &C::encoder, "pixel", {}, "frozen visual encoder: pixel | onnx:PATH"),
      number("encoder-threads", &C::encoder_threads, 0, 0, 256,
             "inference threads of the encoder (0 = one per core)"),
      number("workers", &C::workers, 2, 1, 64, "decode+encode worker threads"),
      number("live-queue", &C::live_queue, 2, 1, 1024,
             "live frames waiting per stream; beyond it the oldest is dropped and counted"),
      number("demo-queue", &C::demo_queue, 4096, 1, 1000000,
             "demo frames waiting per stream; beyond it frames are dropped and reported"),
      number("max-streams", &C::max_streams, 256, 1, 100000, "streams tracked at once"),
      number<std::int64_t>("max-pixels", &C::max_pixels, 40'000'000, 1, 1'000'000'000,
                           "largest accepted image, width * height"),
      number("provisional-interval", &C::provisional_interval, 1.0, 0.0, 3600.0,
             "seconds between provisional subgoal lists during a demo (0 = off)"),
      number("thumbnail-size", &C::thumbnail_size, 96, 8, 1024,
             "longer side of subgoal thumbnails, pixels"),
      number("min-interval", &C::min_interval, 18, 1, 1000000,
             "decomposition: minimal frames between subgoals (m)"),
      number("gamma", &C::gamma, 0.08, 1e-6, 100.0,
             "decomposition: RBF bandwidth of the smoother, 1/frame^2"),
      number("window", &C::window, 0, 0, 1000000, "decomposition: look-back window W (0 = none)"),
      flag("normalize", &C::normalize, false,
           "decomposition: divide each distance curve by its segment-start value"),
      text("goal-mode", &C::goal_mode, "budgeted", proto::goal_mode_names(),
           "default goal mode of live streams"),
      text("reward-mode", &C::reward_mode, "uvd", proto::reward_mode_names(),
           "default reward of live streams"),
      number("epsilon", &C::epsilon, 0.2, 1e-9, 10.0,
             "relay and reward: normalised distance under which a goal is reached"),
      number("delta", &C::delta, 3, 0, 1000000, "relay: budget tolerance, steps"),
      number("alpha", &C::alpha, 5.0, -1e6, 1e6, "reward: weight of the progress term"),
      number("beta", &C::beta, 3.0, -1e6, 1e6, "reward: bonus for reaching the current subgoal"),
      number("gamma-r", &C::gamma_r, 6.0, -1e6, 1e6,
             "reward: bonus for reaching the final subgoal"),
      bot_core_list(),
      text("log-level", &C::log_level, "info",
           {"trace", "debug", "info", "warn", "error", "critical", "off"}, "spdlog level"),
  };
}

}  // namespace

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = build_table();
  return table;
}

Config default_config() {
  Config config;
  for (const auto& option : option_table()) option.set_default(config);
  return config;
}

void add_options(CLI::App& app, Config& config) {
  app.set_config("--config", "", "TOML config file (keys as the long flags; flags win)");
  for (const auto& option : option_table()) option.add_to(app, config);
}

BotCoreMapping parse_bot_core_mapping(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("bot-core: '{}' is not CHANNEL=STREAM", text));
  BotCoreMapping mapping{text.substr(0, eq), text.substr(eq + 1)};
  if (auto problem = stream_id_problem(mapping.stream))
    throw std::invalid_argument(fmt::format("bot-core: stream of '{}' {}", text, *problem));
  return mapping;
}

void validate(const Config& config) {
  if (config.lcm_url.empty()) throw std::invalid_argument("lcm-url: is empty");
  if (config.data_dir.empty()) throw std::invalid_argument("data-dir: is empty");
  if (config.encoder.empty()) throw std::invalid_argument("encoder: is empty");
  for (const char c : config.prefix) {
    if (c <= ' ' || c > '~')
      throw std::invalid_argument("prefix: only printable ASCII without spaces is allowed");
  }
  std::vector<std::string> channels;
  for (const auto& entry : config.bot_core) {
    const BotCoreMapping mapping = parse_bot_core_mapping(entry);
    for (const auto& seen : channels) {
      if (seen == mapping.channel)
        throw std::invalid_argument(
            fmt::format("bot-core: channel '{}' is mapped twice", mapping.channel));
    }
    if (mapping.channel.rfind(config.prefix, 0) == 0 && !config.prefix.empty())
      throw std::invalid_argument(fmt::format(
          "bot-core: channel '{}' starts with the prefix '{}' used by uvdd's own channels",
          mapping.channel, config.prefix));
    channels.push_back(mapping.channel);
  }
}

std::string format_config(const Config& config) {
  std::ostringstream out;
  out << "# uvdd effective configuration (read back with --config FILE)\n";
  for (const auto& option : option_table()) {
    out << "\n# " << option.doc << " (" << option.bounds << ")\n";
    out << option.name << " = " << option.format_value(config) << "\n";
  }
  return out.str();
}

ParseOutcome parse_command_line(int argc, const char* const* argv, std::ostream& out,
                                std::ostream& err) {
  Config config = default_config();
  CLI::App app{"uvdd: the Universal Visual Decomposer daemon on the LCM bus", "uvdd"};
  add_options(app, config);
  bool print_config = false;
  app.add_flag("--print-config", print_config, "print the effective configuration and exit");
  try {
    app.parse(argc, argv);
    validate(config);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return {std::nullopt, 0};
  } catch (const CLI::ParseError& e) {
    err << "uvdd: error: " << e.what() << "\n";
    return {std::nullopt, 2};
  } catch (const std::invalid_argument& e) {
    err << "uvdd: error: " << e.what() << "\n";
    return {std::nullopt, 2};
  }
  if (print_config) {
    out << format_config(config);
    return {std::nullopt, 0};
  }
  return {config, 0};
}

}  // namespace uvd::uvdd
