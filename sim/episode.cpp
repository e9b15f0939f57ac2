#include "sim/episode.h"

#include <random>
#include <stdexcept>

namespace uvd::sim {

bool Episode::success() const {
  for (const auto& c : completion_steps) {
    if (!c) return false;
  }
  return !completion_steps.empty();
}

std::vector<int> Episode::completion_frames() const {
  std::vector<int> frames_done;
  for (const auto& c : completion_steps) {
    if (c) frames_done.push_back(*c);
  }
  return frames_done;
}

Episode run_expert_episode(KitchenEnv& env, Renderer& renderer, const EpisodeSpec& spec,
                           const StepCallback& on_step) {
  if (!(spec.dart_noise >= 0)) throw std::invalid_argument("dart_noise: must be >= 0");
  if (spec.off_camera < 0 || spec.off_camera >= static_cast<int>(spec.order.size()))
    throw std::invalid_argument("off_camera: must leave at least one subtask of the order");
  env.reset(spec.seed);
  for (Subtask s : spec.done_at_start) env.put_in_goal_state(s);
  ScriptedExpert expert(spec.order, expert_seed(spec.seed), spec.expert);
  // Its own stream: the same seed gives the same expert noise with or without DART.
  std::mt19937_64 dart_rng(expert_seed(spec.seed) ^ 0xD1B54A32D192ED03ull);
  std::normal_distribution<double> dart(0.0, spec.dart_noise > 0 ? spec.dart_noise : 1.0);
  auto perturbed = [&](Action action) {
    if (spec.dart_noise > 0 && !expert.done())
      action.displacement += Eigen::Vector3d(dart(dart_rng), dart(dart_rng), dart(dart_rng));
    return action;
  };
  int off_camera_steps = 0;
  while (expert.current() < spec.off_camera && !expert.done() &&
         off_camera_steps < spec.max_steps) {
    env.step(perturbed(expert.act(env)));
    ++off_camera_steps;
  }
  Episode episode;
  episode.order.assign(spec.order.begin() + spec.off_camera, spec.order.end());
  episode.seed = spec.seed;
  std::vector<std::array<float, Action::kSize>> actions;
  std::vector<Eigen::VectorXf> proprio, objects;
  int hold = 0;
  while (static_cast<int>(episode.frames.size()) < spec.max_steps) {
    const Action action = expert.done() ? Action::hold(-1.0) : expert.act(env);
    episode.frames.push_back(renderer.render(env.model(), env.data()));
    actions.push_back(action.to_array());
    proprio.push_back(env.proprio());
    objects.push_back(env.object_state());
    if (on_step) on_step(episode.size() - 1, episode.frames.back());
    if (expert.done() && ++hold > spec.final_hold) break;
    env.step(perturbed(action));
  }
  const int steps = episode.size();
  episode.actions.resize(steps, Action::kSize);
  episode.proprio.resize(steps, proprio.front().size());
  episode.object_state.resize(steps, objects.front().size());
  for (int t = 0; t < steps; ++t) {
    for (int k = 0; k < Action::kSize; ++k) episode.actions(t, k) = actions[t][k];
    episode.proprio.row(t) = proprio[t].transpose();
    episode.object_state.row(t) = objects[t].transpose();
  }
  for (Subtask s : episode.order) {
    auto c = env.completion_steps()[subtask_index(s)];
    if (c) *c -= off_camera_steps;
    if (c && (*c < 0 || *c >= steps)) c.reset();
    episode.completion_steps.push_back(c);
  }
  episode.failed = expert.failed();
  return episode;
}

}  // namespace uvd::sim
