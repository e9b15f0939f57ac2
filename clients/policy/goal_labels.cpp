#include "clients/policy/goal_labels.h"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "daemon/core/baselines.h"

namespace uvd::policy {
namespace {

constexpr int kRandomMin = 3;
constexpr int kRandomMax = 5;

std::uint64_t demo_seed(const EmbeddedEpisode& demo, std::uint64_t seed) {
  return seed * 0x9E3779B97F4A7C15ull + demo.seed;
}

}  // namespace

std::string LabelMethod::name() const {
  switch (kind) {
    case LabelKind::kFinal:
      return "final";
    case LabelKind::kUvd:
      return "uvd";
    case LabelKind::kUniform:
      return "uniform:" + std::to_string(window);
    case LabelKind::kRandom:
      return "random";
    case LabelKind::kOracle:
      return "oracle";
  }
  return "?";
}

LabelMethod parse_label_method(const std::string& text, const std::string& option) {
  const std::string choices = "final, uvd, uniform:W (W >= 1 steps), random, oracle";
  if (text == "final") return {LabelKind::kFinal, 0};
  if (text == "uvd") return {LabelKind::kUvd, 0};
  if (text == "random") return {LabelKind::kRandom, 0};
  if (text == "oracle") return {LabelKind::kOracle, 0};
  try {
    if (const std::optional<int> window = parse_uniform_window(text))
      return {LabelKind::kUniform, *window};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": '" + text + "': " + e.what());
  }
  throw std::invalid_argument(option + ": '" + text + "' is not one of " + choices);
}

std::vector<int> demo_subgoals(const EmbeddedEpisode& demo, const LabelMethod& method,
                               const DecomposeParams& params, std::uint64_t seed) {
  const int frames = demo.size();
  if (frames == 0) throw std::invalid_argument(demo.folder + ": empty demonstration");
  switch (method.kind) {
    case LabelKind::kFinal:
      return final_goal_subgoals(frames);
    case LabelKind::kUvd:
      return decompose(demo.decomposed(), params);
    case LabelKind::kUniform:
      return near_future_subgoals(frames, method.window);
    case LabelKind::kRandom: {
      std::mt19937_64 rng(demo_seed(demo, seed));
      const int count = std::uniform_int_distribution<int>(kRandomMin, kRandomMax)(rng);
      return random_subgoals(frames, count + 1, rng());  // N in all: count + the last
    }
    case LabelKind::kOracle:
      if (!demo.has_ground_truth) {
        throw std::invalid_argument(demo.folder +
                                    ": oracle labels need the ground-truth completion steps "
                                    "(meta.json completion_steps: only the sim has them)");
      }
      return oracle_subgoals(frames, demo.completions);
  }
  throw std::logic_error("demo_subgoals: unknown label kind");
}

std::vector<int> goal_frames(const EmbeddedEpisode& demo, const LabelMethod& method,
                             const DecomposeParams& params, std::uint64_t seed) {
  const int frames = demo.size();
  std::vector<int> goals(frames);
  if (method.kind == LabelKind::kUniform) {
    std::mt19937_64 rng(demo_seed(demo, seed));
    std::uniform_int_distribution<int> ahead(1, method.window);
    for (int t = 0; t < frames; ++t) goals[t] = std::min(frames - 1, t + ahead(rng));
    return goals;
  }
  const std::vector<int> subgoals = demo_subgoals(demo, method, params, seed);
  const std::vector<int> index = relabel(subgoals, frames);
  for (int t = 0; t < frames; ++t) goals[t] = subgoals[index[t]];
  return goals;
}

}  // namespace uvd::policy
