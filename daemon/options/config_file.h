#pragma once
/// @file --config FILE and --print-config on a CLI11 command (a program or a subcommand):
/// CLI11 2.1 reads config files only for the top-level app and does not unescape TOML
/// strings, so the file is applied here, after parsing, to the options the command line left
/// alone.

#include <CLI/CLI.hpp>

namespace uvd::options {

/// Declares --config FILE and --print-config on `command`.
void add_config_file_options(CLI::App& command);

/// After `command` was parsed: if --config FILE was given, sets every option the file names
/// that the command line did not (flags win), with the options' own checks. Throws
/// ConfigFileError "FILE:LINE: reason" for an unreadable file, an unknown key or a bad value.
void apply_config_file(CLI::App& command);

/// True if --print-config was given on `command`.
bool print_config_requested(const CLI::App& command);

}  // namespace uvd::options
