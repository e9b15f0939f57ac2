/// @file Entry point of `uvd-policy`, the learned goal-conditioned policy.

#include <iostream>
#include <stdexcept>

#include "clients/policy/app/commands.h"
#include "daemon/options/help_markdown.h"
#include "daemon/options/last_resort.h"

int main(int argc, char** argv) {
  return uvd::options::run_main("uvd-policy", [&] {
    CLI::App app{"uvd-policy: goal-conditioned behaviour cloning on frozen embeddings (libtorch)"};
    app.require_subcommand(1);
    uvd::policy::add_train_command(app);
    uvd::policy::add_evaluate_command(app);
    uvd::policy::add_run_command(app);
    uvd::policy::add_table_command(app);
    uvd::policy::add_rl_command(app);
    uvd::policy::add_dataset_command(app);
    uvd::options::add_help_markdown(app, "uvd-policy", std::cout);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    } catch (const uvd::policy::ExitStatus& e) {
      return e.code;
    } catch (const std::invalid_argument& e) {
      std::cerr << "uvd-policy: error: " << e.what() << "\n";
      return 2;
    }
    return 0;
  });
}
