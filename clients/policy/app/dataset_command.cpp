/// @file `uvd-policy dataset check|import`: a dataset folder checked the way `train` reads it,
/// and one assembled from `uvd batch run`'s embeddings and the user's actions. Declared on CLI11
/// directly: they are file tools with no training option (no --config).

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "clients/policy/app/commands.h"
#include "clients/policy/dataset_check.h"
#include "clients/policy/dataset_import.h"
#include "clients/term/progress_bar.h"

namespace uvd::policy {
namespace {

struct DatasetOptions {
  std::string dir;
  ImportOptions import;
  bool quiet = false;
};

void run_check(const DatasetOptions& options) {
  term::ProgressBar bar("check", !options.quiet && term::stderr_is_terminal(), "episodes",
                        "episodes/s");
  const DatasetReport report =
      check_dataset(options.dir, [&](int done, int total) { bar.update(done, total); });
  bar.finish();
  for (const DatasetProblem& p : report.problems) std::cout << p.text() << "\n";
  std::cout << "dataset check: " << format_summary(options.dir, report) << "\n";
  std::cout.flush();
  if (!report.clean()) throw ExitStatus{kDatasetProblemsExit};
}

void run_import(const DatasetOptions& options) {
  const ImportResult result = import_batch(options.import);
  if (!result.unused.empty()) {
    std::cout << fmt::format(
        "dataset import: {} batch episode{} without an --actions folder left "
        "out: {}\n",
        result.unused.size(), result.unused.size() == 1 ? "" : "s", fmt::join(result.unused, ", "));
  }
  std::cout << fmt::format(
      "dataset import: wrote {}: {} episodes, {} frames, embeddings of {} (train with that "
      "--encoder)\n",
      options.import.out, result.episodes, result.frames, result.encoder);
}

}  // namespace

void add_dataset_command(CLI::App& app) {
  CLI::App* dataset = app.add_subcommand(
      "dataset", "Datasets of your own: check one, or import `uvd batch run` outputs");
  dataset->require_subcommand(1);
  auto options = std::make_shared<DatasetOptions>();

  CLI::App* check = dataset->add_subcommand(
      "check",
      fmt::format("Name every problem of a dataset folder, one line each, then a summary; exit "
                  "0 when clean, {} when a problem was found",
                  kDatasetProblemsExit));
  check->add_option("DIR", options->dir, "Dataset folder (docs/policies.md#your-own-data)")
      ->required();
  check->add_flag("--quiet", options->quiet, "No progress bar");
  check->callback([options] { run_check(*options); });

  CLI::App* import = dataset->add_subcommand(
      "import", "Make a training dataset of `uvd batch run` embeddings and your actions");
  import
      ->add_option("--batch", options->import.batch,
                   "The --out folder of `uvd batch run` (episodes/ID/embeddings.npy)")
      ->required();
  import
      ->add_option("--actions", options->import.actions,
                   "Folder of ID/ folders (one per batch episode) with actions.npy, proprio.npy "
                   "and optionally meta.json, object_state.npy")
      ->required();
  import->add_option("--out", options->import.out, "Dataset folder to write (new or empty)")
      ->required();
  import->callback([options] { run_import(*options);
});
}  // namespace uvd::policy

}  // namespace uvd::policy
