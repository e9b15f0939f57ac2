/// @file `uvd-sim generate`: scripted demonstrations on disk, every order of a task set x seeds.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>

#include "clients/term/progress_bar.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {
    "tasks",     "seeds",  "seed",       "width",     "height", "out",   "format",
    "max-steps", "timing", "dart-noise", "one-order", "clips",  "force", "quiet"};

bool is_episode_folder(const std::filesystem::directory_entry& entry) {
  return entry.is_directory() && entry.path().filename().string().rfind("episode_", 0) == 0;
}

/// Refuses to write into a dataset already in `out` (its index.json or an episode_* folder);
/// with --force, removes those first, so no episode of the old dataset is left beside the new.
void clear_output(const std::string& out, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return;
  std::vector<fs::path> old;
  if (fs::exists(fs::path(out) / episode_folder::kIndex))
    old.push_back(fs::path(out) / episode_folder::kIndex);
  for (const auto& entry : fs::directory_iterator(out))
    if (is_episode_folder(entry)) old.push_back(entry.path());
  if (old.empty()) return;
  if (!force)
    throw std::invalid_argument("--out: '" + out + "' already holds a dataset (" +
                                old.front().filename().string() +
                                "); give another folder, or --force to replace it");
  for (const fs::path& path : old) fs::remove_all(path);
}

/// The spec of clip `index`: one subtask of `tasks` in turn; each other part of `tasks` done at
/// the start with probability 1/2, and with probability 1/2 one of those left done first off
/// camera, so the clip starts with the robot where that skill left it (drawn from the seed).
void make_clip(const std::vector<Subtask>& tasks, int index, EpisodeSpec& spec) {
  const Subtask subtask = tasks[static_cast<std::size_t>(index) % tasks.size()];
  std::mt19937_64 rng(spec.seed ^ 0xC2B2AE3D27D4EB4Full);
  std::vector<Subtask> left;
  for (Subtask other : tasks) {
    if (other == subtask) continue;
    if (std::bernoulli_distribution(0.5)(rng)) {
      spec.done_at_start.push_back(other);
    } else {
      left.push_back(other);
    }
  }
  spec.order = {subtask};
  if (!left.empty() && std::bernoulli_distribution(0.5)(rng)) {
    spec.order.insert(spec.order.begin(), left[rng() % left.size()]);
    spec.off_camera = 1;
  }
}

void run(const SimConfig& config) {
  if (config.out.empty()) throw std::invalid_argument("--out: required (dataset folder)");
  const VideoFormat format = parse_video_format(config.format, "--format");
  const std::vector<Subtask> tasks = parse_task_order(config.tasks);
  const auto orders =
      config.one_order ? std::vector<std::vector<Subtask>>{tasks} : all_orders(tasks);
  if (config.clips && config.one_order)
    throw std::invalid_argument("--clips: not with --one-order (a clip is one subtask)");
  const int total = config.clips ? config.seeds : static_cast<int>(orders.size()) * config.seeds;
  const ExpertParams expert =
      ExpertParams::with_timing(parse_expert_timing(config.timing, "--timing"));
  clear_output(config.out, config.force);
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
    if (config.clips) make_clip(tasks, i, spec);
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
  if (config.clips) {
    std::cout << "wrote " << total << " single-subtask clips of " << tasks.size() << " subtasks to ";
  } else {
    std::cout << "wrote " << total << " episodes (" << orders.size() << " orders x "
              << config.seeds << " seeds) to ";
  }
  std::cout << config.out << "; " << failures << " incomplete\n";
}

}  // namespace

void add_generate_command(CLI::App& app) {
  add_sim_command(app, "generate",
                  "Write scripted demonstrations: every order of --tasks (or just the order given, "
                  "--one-order) x --seeds episodes",
                  kOptions, run);
}

}  // namespace uvd::sim
