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
    "tasks", "episodes", "seed",      "width",     "height", "encoder", "tolerance", "min-interval",
    "gamma", "window",   "normalize", "max-steps", "timing", "json",    "quiet"};

/// Scores of one method at the tolerance and at twice the tolerance.
struct MethodScores {
  SubgoalScore narrow;
  SubgoalScore wide;
};

nlohmann::json score_json(const SubgoalScore& s) {
  return {{"recall", s.recall()},
          {"precision", s.precision()},
          {"subgoals_per_subtask", s.subgoals_per_subtask()},
          {"hits", s.hits},
          {"precise", s.precise},
          {"ground_truth", s.ground_truth},
          {"subgoals", s.subgoals}};
}

void add(MethodScores& scores, const std::vector<int>& subgoals, const std::vector<int>& truth,
         int tolerance) {
  scores.narrow += score_subgoals(subgoals, truth, tolerance);
  scores.wide += score_subgoals(subgoals, truth, 2 * tolerance);
}

void run(const SimConfig& config) {
  const auto orders = all_orders(parse_task_order(config.tasks));
  const DecomposeParams params = decompose_params(config);
  validate(params);
  auto encoder = encode::make_encoder(config.encoder);
  const ExpertParams expert =
      ExpertParams::with_timing(parse_expert_timing(config.timing, "--timing"));
  KitchenEnv env;
  Renderer renderer(env.model(), config.width, config.height);
  term::ProgressBar progress("quality", !config.quiet && term::stderr_is_terminal(), "episodes",
                             "episodes/s");
  MethodScores uvd, equal, random;
  nlohmann::json episodes = nlohmann::json::array();
  int incomplete = 0;
  for (int i = 0; i < config.episodes; ++i) {
    EpisodeSpec spec;
    spec.order = orders[i % orders.size()];
    spec.seed = config.seed + static_cast<std::uint64_t>(i);
    spec.max_steps = config.max_steps;
    spec.expert = expert;
    const Episode episode = run_expert_episode(env, renderer, spec);
    incomplete += episode.success() ? 0 : 1;
    const EpisodeQuality q = evaluate_episode(episode, *encoder, params, config.tolerance);
    add(uvd, q.uvd, q.ground_truth, config.tolerance);
    add(equal, q.equal, q.ground_truth, config.tolerance);
    add(random, q.random, q.ground_truth, config.tolerance);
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

  const int t = config.tolerance;
  std::printf("decomposition quality: %d demos (%s timing), encoder %s, %d GT subtasks%s\n",
              config.episodes, config.timing.c_str(), encoder->name().c_str(),
              uvd.narrow.ground_truth,
              incomplete ? (" (" + std::to_string(incomplete) + " demos incomplete)").c_str() : "");
  std::printf(
      "  recall: share of GT completions with a subgoal within +-N control steps\n"
      "  precision: share of subgoals within +-N steps of some GT completion\n");
  const std::string r1 = "recall+-" + std::to_string(t), r2 = "recall+-" + std::to_string(2 * t);
  const std::string p1 = "prec.+-" + std::to_string(t), p2 = "prec.+-" + std::to_string(2 * t);
  std::printf("  %-16s %10s %10s %10s %10s %10s\n", "method", r1.c_str(), r2.c_str(), p1.c_str(),
              p2.c_str(), "per GT");
  const std::pair<const char*, const MethodScores*> rows[] = {
      {"uvd", &uvd}, {"equally spaced", &equal}, {"random", &random}};
  for (const auto& [name, s] : rows) {
    std::printf("  %-16s %10.3f %10.3f %10.3f %10.3f %10.2f\n", name, s->narrow.recall(),
                s->wide.recall(), s->narrow.precision(), s->wide.precision(),
                s->narrow.subgoals_per_subtask());
  }
  if (!config.json.empty()) {
    const nlohmann::json json = {{"episodes", config.episodes},
                                 {"encoder", encoder->name()},
                                 {"encoder_fingerprint", encoder->fingerprint()},
                                 {"timing", config.timing},
                                 {"tolerance", config.tolerance},
                                 {"wide_tolerance", 2 * config.tolerance},
                                 {"min_interval", params.min_interval},
                                 {"gamma", params.gamma},
                                 {"window", params.window.value_or(0)},
                                 {"normalize", params.normalize},
                                 {"incomplete_demos", incomplete},
                                 {"uvd", score_json(uvd.narrow)},
                                 {"equally_spaced", score_json(equal.narrow)},
                                 {"random", score_json(random.narrow)},
                                 {"wide",
                                  {{"uvd", score_json(uvd.wide)},
                                   {"equally_spaced", score_json(equal.wide)},
                                   {"random", score_json(random.wide)}}},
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
