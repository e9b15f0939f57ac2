/// @file Entry point of the `uvd` command-line tool.

#include <iostream>

#include "clients/cli/commands.h"
#include "daemon/options/help_markdown.h"
#include "daemon/options/last_resort.h"

int main(int argc, char** argv) {
  return uvd::options::run_main("uvd", [&] {
    CLI::App app{"uvd: Universal Visual Decomposer - subgoals and rewards from robot videos"};
    app.require_subcommand(1);
    uvd::cli::add_decompose_command(app);
    uvd::cli::add_embed_command(app);
    uvd::cli::add_preprocess_command(app);
    uvd::cli::add_synth_command(app);
    uvd::cli::add_stream_command(app);
    uvd::cli::add_monitor_command(app);
    uvd::cli::add_view_command(app);
    uvd::cli::add_tasks_command(app);
    uvd::cli::add_batch_command(app);
    uvd::cli::add_control_commands(app);

    uvd::options::add_help_markdown(app, "uvd", std::cout);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    } catch (const uvd::cli::InputError& e) {
      std::cerr << "uvd: error: " << e.what() << "\n";
      return 2;
    } catch (const uvd::cli::PartialFailure& e) {
      std::cerr << "uvd: error: " << e.what() << "\n";
      return e.exit_code;
    } catch (const std::invalid_argument& e) {
      std::cerr << "uvd: error: " << e.what() << "\n";
      return 2;
    }
    return 0;
  });
}
