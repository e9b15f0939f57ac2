/// @file Entry point of `uvd-policy-run`, the robot-side policy process: `uvd-policy run` alone,
/// with the same options (and --config files), linked without the simulator (no MuJoCo, no
/// EGL) and without the training and evaluation code.

#include <iostream>
#include <stdexcept>

#include "clients/policy/app/commands.h"
#include "daemon/options/last_resort.h"

int main(int argc, char** argv) {
  return uvd::options::run_main("uvd-policy-run", [&] {
    CLI::App app{
        "uvd-policy-run: the learned policy as a process on the LCM bus (as `uvd-policy run`; "
        "links no simulator)"};
    uvd::policy::add_run_options(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    } catch (const std::invalid_argument& e) {
      std::cerr << "uvd-policy-run: error: " << e.what() << "\n";
      return 2;
    }
    return 0;
  });
}
