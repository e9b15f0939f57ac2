/// @file Entry point of `uvd-sim`, the MuJoCo kitchen simulator.

#include <iostream>
#include <stdexcept>

#include "daemon/options/help_markdown.h"
#include "daemon/options/last_resort.h"
#include "sim/app/commands.h"

int main(int argc, char** argv) {
  return uvd::options::run_main("uvd-sim", [&] {
    CLI::App app{"uvd-sim: the MuJoCo kitchen - scripted demos, datasets, quality, bus rollouts"};
    app.require_subcommand(1);
    uvd::sim::add_render_command(app);
    uvd::sim::add_generate_command(app);
    uvd::sim::add_quality_command(app);
    uvd::sim::add_record_command(app);
    uvd::sim::add_rollout_command(app);
    uvd::sim::add_expert_command(app);
    uvd::options::add_help_markdown(app, "uvd-sim", std::cout);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "uvd-sim: error: " << e.what() << "\n";
      return 2;
    }
    return 0;
  });
}
