/// @file `uvd synth`: writes a synthetic demonstration's embeddings (for demos and benchmarks).

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "clients/cli/commands.h"
#include "daemon/core/synthetic.h"
#include "daemon/io/npy.h"

namespace uvd::cli {
namespace {

struct SynthOptions {
  std::string out_path;
  std::string meta_path;
  SyntheticDemoParams params;
};

void run(const SynthOptions& options) {
  SyntheticDemo demo;
  try {
    demo = synthetic_demo(options.params);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  try {
    io::write_embeddings_npy(options.out_path, demo.embeddings);
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--out: ") + e.what());
  }
  if (!options.meta_path.empty()) {
    std::ofstream meta(options.meta_path);
    if (!meta) throw InputError("--meta: cannot open '" + options.meta_path + "' for writing");
    meta << nlohmann::json{{"num_frames", demo.embeddings.rows()},
                           {"dim", demo.embeddings.cols()},
                           {"completions", demo.completions},
                           {"seed", options.params.seed}}
                .dump(2)
         << "\n";
  }
  std::cout << "wrote " << options.out_path << ": " << demo.embeddings.rows() << " frames x "
            << demo.embeddings.cols() << " dims, " << demo.completions.size() << " subtasks\n";
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto options = std::make_shared<SynthOptions>();
  CLI::App* command = app.add_subcommand(
      "synth", "Write synthetic demonstration embeddings with known subtask ends");
  command->add_option("--out", options->out_path, "Output .npy (float32, frames x dims)")
      ->required();
  command->add_option("--meta", options->meta_path, "Also write the subtask ends as JSON here");
  command->add_option("--subtasks", options->params.num_subtasks, "Number of subtasks")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--frames-per-subtask", options->params.frames_per_subtask, "Frames per subtask")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000000));
  command->add_option("--pause", options->params.pause_frames, "Resting frames after each move")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--dim", options->params.dim, "Embedding dimension")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  command->add_option("--noise", options->params.noise, "Gaussian noise standard deviation")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--seed", options->params.seed, "Random seed")->capture_default_str();
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
