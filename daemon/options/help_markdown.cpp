/// @file --help-markdown: a command's options as a Markdown table.

#include "daemon/options/help_markdown.h"

#include <fmt/format.h>

#include <vector>

namespace uvd::options {
namespace {

constexpr const char* kFlag = "--help-markdown";

// A table cell: '|' would end it, a newline would end the row.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string code(const std::string& text) { return text.empty() ? "" : "`" + cell(text) + "`"; }

// "uvd batch run": the program and the subcommand names from the root down to `command`.
std::string full_name(const CLI::App& command, const std::string& program) {
  std::vector<std::string> names;
  for (const CLI::App* app = &command; app->get_parent() != nullptr; app = app->get_parent())
    names.insert(names.begin(), app->get_name());
  std::string name = program;
  for (const auto& sub : names) name += " " + sub;
  return name;
}

std::string option_table(const CLI::App& command) {
  std::vector<const CLI::Option*> positionals;
  std::vector<const CLI::Option*> named;
  for (const CLI::Option* option : command.get_options()) {
    if (option == command.get_help_ptr() || option->check_lname(kFlag + 2)) continue;
    (option->nonpositional() ? named : positionals).push_back(option);
  }
  if (positionals.empty() && named.empty()) return "No options.\n";
  std::string out = "| option | value | default | meaning |\n|---|---|---|---|\n";
  const auto row = [&out](const std::string& name, const CLI::Option& option) {
    std::string meaning = cell(option.get_description());
    if (option.get_required()) meaning = "required; " + meaning;
    out += fmt::format("| {} | {} | {} | {} |\n", name, code(option.get_type_name()),
                       code(option.get_default_str()), meaning);
  };
  for (const CLI::Option* option : positionals) row(code(option->get_name()), *option);
  for (const CLI::Option* option : named) row(code(option->get_name(false, true)), *option);
  return out;
}

void add_leaves(const CLI::App& command, const std::string& program, std::string& out) {
  const std::vector<const CLI::App*> subcommands =
      command.get_subcommands([](const CLI::App*) { return true; });
  if (subcommands.empty()) {
    out += fmt::format("\n### {}\n\n{}\n\n{}", full_name(command, program),
                       command.get_description(), option_table(command));
    return;
  }
  for (const CLI::App* sub : subcommands) add_leaves(*sub, program, out);
}

}  // namespace

std::string format_markdown(const CLI::App& command, const std::string& program) {
  if (command.get_subcommands([](const CLI::App*) { return true; }).empty())
    return option_table(command);
  std::string out;
  add_leaves(command, program, out);
  return out.substr(1);  // no blank line before the first heading
}

void add_help_markdown(CLI::App& app, const std::string& program, std::ostream& out) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    add_help_markdown(*sub, program, out);
  app.add_flag_callback(
         kFlag,
         [&app, program, &out] {
           out << format_markdown(app, program);
           throw CLI::Success();
         },
         "print the options as a Markdown table (docs/options.md) and exit")
      ->configurable(false);
}

}  // namespace uvd::options
