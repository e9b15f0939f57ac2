#pragma once
/// @file --help-markdown: a command's options (the ones its option table and its own code
/// declared on CLI11, as --help lists them) as a Markdown table, so that the option reference
/// in docs/ is generated from the program (deploy/gen_docs_options.sh), never written by hand.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace uvd::options {

/// The options of `command` as a Markdown table: option, value, default, meaning (positionals
/// first, --help and --help-markdown left out). A command with subcommands gives, for every
/// command below it that has none, a "### PROGRAM SUB..." heading, its description and its
/// table. `program` names the root command ("uvd").
std::string format_markdown(const CLI::App& command, const std::string& program);

/// Declares --help-markdown on `app` and on every subcommand below it (call it once every
/// subcommand exists): it prints format_markdown() of its command on `out` and stops the parse
/// with CLI::Success (exit code 0, nothing run, required options not asked for).
void add_help_markdown(CLI::App& app, const std::string& program, std::ostream& out);

}  // namespace uvd::options
