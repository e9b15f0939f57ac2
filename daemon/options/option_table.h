#pragma once
/// @file What works on a whole option table: defaults, declaring the options on a CLI11
/// command, picking a subcommand's options, printing the effective configuration as a TOML
/// file --config reads back.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/options/config_file.h"
#include "daemon/options/option.h"

namespace uvd::options {

/// The options of several tables, in order (a program's own options around shared ones).
template <typename Config>
OptionTable<Config> join_tables(std::initializer_list<OptionTable<Config>> parts) {
  OptionTable<Config> table;
  for (const auto& part : parts) table.insert(table.end(), part.begin(), part.end());
  return table;
}

/// A Config with every option of `table` at its default.
template <typename Config>
Config default_config(const OptionTable<Config>& table) {
  Config config;
  for (const auto& option : table) option.set_default(config);
  return config;
}

/// The option called `name`; throws std::logic_error if the table has none.
template <typename Config>
const Option<Config>& find_option(const OptionTable<Config>& table, const std::string& name) {
  for (const auto& option : table) {
    if (option.name == name) return option;
  }
  throw std::logic_error(fmt::format("option table: no option '{}'", name));
}

/// The named options of `table`, in the order of `names` (a subcommand's share of a table).
template <typename Config>
OptionTable<Config> select_options(const OptionTable<Config>& table,
                                   const std::vector<std::string>& names) {
  OptionTable<Config> selected;
  for (const auto& name : names) selected.push_back(find_option(table, name));
  return selected;
}

/// Declares every option of `table` on `command`, bound to `config`. A command whose table
/// covers all its options also takes add_config_file_options() (config_file.h).
template <typename Config>
void add_options(CLI::App& command, Config& config, const OptionTable<Config>& table) {
  for (const auto& option : table) option.add_to(command, config);
}

/// The effective configuration as a TOML file --config reads back: every option with its doc
/// and bounds as a comment. `program` names the command in the heading ("uvdd").
template <typename Config>
std::string format_config(const std::string& program, const OptionTable<Config>& table,
                          const Config& config) {
  std::string out =
      fmt::format("# {} effective configuration (read back with --config FILE)\n", program);
  for (const auto& option : table) {
    out += fmt::format("\n# {} ({})\n{} = {}\n", option.doc, option.bounds, option.name,
                       option.format_value(config));
  }
  return out;
}

}  // namespace uvd::options
