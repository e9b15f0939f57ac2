/// @file --help-markdown: a command's options as a Markdown table, every subcommand's under its
/// own heading, and the flag itself prints and stops the parse.

#include "daemon/options/help_markdown.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "daemon/options/option_table.h"

namespace uvd::options {
namespace {

struct Toy {
  int workers = 0;
  std::string mode;
  std::string out;
};

OptionTable<Toy> toy_table() {
  return {
      number("workers", &Toy::workers, 2, 1, 64, "worker threads"),
      choice("mode", &Toy::mode, "fast", {"fast", "slow"}, "how: fast|slow"),
  };
}

TEST(HelpMarkdown, TableRowsComeFromTheOptionTable) {
  Toy toy = default_config(toy_table());
  CLI::App app{"toy"};
  add_options(app, toy, toy_table());
  app.add_option("FILE", toy.out, "input file")->required();
  EXPECT_EQ(format_markdown(app, "toy"),
            "| option | value | default | meaning |\n"
            "|---|---|---|---|\n"
            "| `FILE` | `TEXT` |  | required; input file |\n"
            "| `--workers` | `INT:INT in [1 - 64]` | `2` | worker threads |\n"
            "| `--mode` | `TEXT:{fast,slow}` | `fast` | how: fast\\|slow |\n");
}

TEST(HelpMarkdown, EveryLeafCommandGetsItsHeading) {
  CLI::App app{"toy"};
  CLI::App* tasks = app.add_subcommand("tasks", "the task library");
  tasks->add_subcommand("list", "list them");
  tasks->add_subcommand("show", "show one")->add_flag("--json", "as JSON");
  app.add_subcommand("run", "run it");
  EXPECT_EQ(format_markdown(app, "toy"),
            "### toy tasks list\n\nlist them\n\nNo options.\n"
            "\n### toy tasks show\n\nshow one\n\n"
            "| option | value | default | meaning |\n|---|---|---|---|\n"
            "| `--json` |  |  | as JSON |\n"
            "\n### toy run\n\nrun it\n\nNo options.\n");
}

TEST(HelpMarkdown, TheFlagPrintsItsCommandAndRunsNothing) {
  std::ostringstream out;
  bool ran = false;
  CLI::App app{"toy"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run it");
  std::string input;
  run->add_option("--input", input, "what to read")->required();
  run->callback([&ran] { ran = true; });
  add_help_markdown(app, "toy", out);
  EXPECT_THROW(app.parse("run --help-markdown", false), CLI::Success);
  EXPECT_FALSE(ran);
  EXPECT_EQ(out.str(),
            "| option | value | default | meaning |\n|---|---|---|---|\n"
            "| `--input` | `TEXT` |  | required; what to read |\n");
}

}  // namespace
}  // namespace uvd::options
