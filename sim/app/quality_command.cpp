/// @file `uvd-sim quality`: M scripted demonstrations decomposed offline with a frozen encoder;
/// recall of ground-truth completions for UVD and the baselines.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "clients/term/progress_bar.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/quality.h"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {
    "tasks",        "episodes", "seed",   "width",     "height",    "encoder", "tolerance",
    "min-interval", "gamma",    "window", "normalize", "max-steps", "json",    "quiet"};

nlohmann::json score_json(const SubgoalScore& s) {
  return {{"recall", s.recall()},
          {"subgoals_per_subtask", s.subgoals_per_subtask()},
          {"hits", s.hits},
          {"ground_truth", s.ground_truth},
          {"subgoals", s.subgoals}};
}

void run(const SimConfig& config) {
  const auto orders = all_orders(parse_task_order(config.tasks));
  const DecomposeParams params = decompose_params(config);
  validate(params);
  auto encoder = encode::make_encoder(config.encoder);
  KitchenEnv env;
  Renderer renderer(env.model(), config.width, config.height);
  term::ProgressBar progress("quality", !config.quiet && term::stderr_is_terminal());
  SubgoalScore uvd, equal, random;
  nlohmann::json episodes = nlohmann::json::array();
  int incomplete = 0;
  for (int i = 0; i < config.episodes; ++i) {
    EpisodeSpec spec;
    spec.order = orders[i % orders.size()];
    spec.seed = config.seed + static_cast<std::uint64_t>(i);
    spec.max_steps = config.max_steps;
    const Episode episode = run_expert_episode(env, renderer, spec);
    incomplete += episode.success() ? 0 : 1;
    const EpisodeQuality q = evaluate_episode(episode, *encoder, params, config.tolerance);
    uvd += q.uvd_score;
    equal += q.equal_score;
    random += q.random_score;
    episodes.push_back({{"task_order", format_task_order(spec.order)},
                        {"seed", spec.seed},
                        {"num_steps", episode.size()},
                        {"ground_truth", q.ground_truth},
                        {"uvd", q.uvd},
                        {"equal", q.equal},
                        {"random", q.random}});
    progress.update(i + 1, config.episodes);
  }
  progress.finish();

  std::printf(
      "decomposition quality: %d demos, encoder %s, +-%d control steps, %d GT subtasks"
      "%s\n",
      config.episodes, encoder->name().c_str(), config.tolerance, uvd.ground_truth,
      incomplete ? (" (" + std::to_string(incomplete) + " demos incomplete)").c_str() : "");
  std::printf("  %-16s %8s %22s\n", "method", "recall", "subgoals per subtask");
  const std::pair<const char*, const SubgoalScore*> rows[] = {
      {"uvd", &uvd}, {"equally spaced", &equal}, {"random", &random}};
  for (const auto& [name, score] : rows) {
    std::printf("  %-16s %8.3f %22.2f\n", name, score->recall(), score->subgoals_per_subtask());
  }
  if (!config.json.empty()) {
    const nlohmann::json json = {{"episodes", config.episodes},
                                 {"encoder", encoder->name()},
                                 {"encoder_fingerprint", encoder->fingerprint()},
                                 {"tolerance", config.tolerance},
                                 {"min_interval", params.min_interval},
                                 {"gamma", params.gamma},
                                 {"window", params.window.value_or(0)},
                                 {"normalize", params.normalize},
                                 {"incomplete_demos", incomplete},
                                 {"uvd", score_json(uvd)},
                                 {"equally_spaced", score_json(equal)},
                                 {"random", score_json(random)},
                                 {"per_episode", episodes}};
    if (config.json == "-") {
      std::cout << json.dump(2) << "\n";
    } else {
      std::ofstream out(config.json);
      out << json.dump(2) << "\n";
      if (!out) throw std::invalid_argument("--json: cannot write '" + config.json + "'");
    }
  }
}

}  // namespace

void add_quality_command(CLI::App& app) {
  add_sim_command(app, "quality",
                  "Generate demos, decompose each offline, score recall of GT completions",
                  kOptions, run);
}

}  // namespace uvd::sim
