/// @file `uvd-sim generate`: scripted demonstrations on disk, every order of a task set x seeds.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "clients/term/progress_bar.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {"tasks",  "seeds",      "seed",      "width",
                                           "height", "out",        "format",    "max-steps",
                                           "timing", "dart-noise", "one-order", "quiet"};

void run(const SimConfig& config) {
  if (config.out.empty()) throw std::invalid_argument("--out: required (dataset folder)");
  const VideoFormat format = parse_video_format(config.format, "--format");
  const std::vector<Subtask> tasks = parse_task_order(config.tasks);
  const auto orders =
      config.one_order ? std::vector<std::vector<Subtask>>{tasks} : all_orders(tasks);
  const int total = static_cast<int>(orders.size()) * config.seeds;
  const ExpertParams expert =
      ExpertParams::with_timing(parse_expert_timing(config.timing, "--timing"));
  KitchenEnv env;
  Renderer renderer(env.model(), config.width, config.height);
  term::ProgressBar progress("generate", !config.quiet && term::stderr_is_terminal(), "episodes",
                             "episodes/s");
  std::vector<DatasetEntry> index;
  int failures = 0;
  for (int i = 0; i < total; ++i) {
    EpisodeSpec spec;
    spec.order = orders[i % orders.size()];
    spec.seed = config.seed + static_cast<std::uint64_t>(i);
    spec.max_steps = config.max_steps;
    spec.expert = expert;
    spec.dart_noise = config.dart_noise;
    const Episode episode = run_expert_episode(env, renderer, spec);
    char name[32];
    std::snprintf(name, sizeof(name), "episode_%05d", i);
    write_episode(episode, (std::filesystem::path(config.out) / name).string(), format);
    failures += episode.success() ? 0 : 1;
    index.push_back(dataset_entry(episode, name));
    progress.update(i + 1, total);
  }
  progress.finish();
  write_dataset_index(config.out, index);
  std::cout << "wrote " << total << " episodes (" << orders.size() << " orders x " << config.seeds
            << " seeds) to " << config.out << "; " << failures << " incomplete\n";
}

}  // namespace

void add_generate_command(CLI::App& app) {
  add_sim_command(app, "generate",
                  "Write scripted demonstrations: every order of --tasks (or just the order given, "
                  "--one-order) x --seeds episodes",
                  kOptions, run);
}

}  // namespace uvd::sim
