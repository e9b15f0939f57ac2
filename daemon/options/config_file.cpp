/// @file --config FILE and --print-config on a CLI11 command.

#include "daemon/options/config_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "daemon/options/toml.h"

namespace uvd::options {
namespace {

// " (did you mean 'min-interval'?)" for a key written with underscores, as in Python or most
// TOML files, when the option with hyphens exists; else empty.
std::string suggestion(const CLI::App& command, const std::string& key) {
  std::string hyphens = key;
  std::replace(hyphens.begin(), hyphens.end(), '_', '-');
  if (hyphens == key) return "";
  const CLI::Option* option = command.get_option_no_throw("--" + hyphens);
  if (option == nullptr || !option->get_configurable()) return "";
  return fmt::format(" (did you mean '{}'? keys are spelled as the long flags)", hyphens);
}

}  // namespace

void add_config_file_options(CLI::App& command) {
  command.add_option("--config", "TOML config file (keys as the long flags; flags win)")
      ->type_name("FILE")
      ->configurable(false);
  command
      .add_flag("--print-config", "print the effective configuration (a --config file) and exit")
      ->configurable(false);
}

void apply_config_file(CLI::App& command) {
  const CLI::Option* file = command.get_option("--config");
  if (file->count() == 0) return;
  const std::string path = file->as<std::string>();
  std::ifstream in(path);
  if (!in) throw ConfigFileError(fmt::format("--config: cannot read '{}'", path));
  for (const ConfigEntry& entry : read_config_entries(in, path)) {
    const std::string where = fmt::format("{}:{}", path, entry.line);
    CLI::Option* option = command.get_option_no_throw("--" + entry.key);
    if (option == nullptr || !option->get_configurable())
      throw ConfigFileError(fmt::format("{}: unknown option '{}'{}", where, entry.key,
                                        suggestion(command, entry.key)));
    if (option->count() > 0) continue;  // the command line wins
    if (entry.is_array && option->get_items_expected_max() <= 1)
      throw ConfigFileError(fmt::format("{}: {} takes one value, not an array", where, entry.key));
    if (entry.values.empty()) continue;  // an empty list: list options start empty
    try {
      if (option->get_expected_min() == 0) {
        option->add_result(option->get_flag_value(entry.key, entry.values.front()));
      } else {
        option->add_result(entry.values);
      }
      option->run_callback();
    } catch (const CLI::ParseError& e) {
      throw ConfigFileError(fmt::format("{}: {}", where, e.what()));
    }
  }
}

bool print_config_requested(const CLI::App& command) {
  return command.get_option("--print-config")->count() > 0;
}

}  // namespace uvd::options
