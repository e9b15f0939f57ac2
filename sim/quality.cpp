#include "sim/quality.h"

#include <algorithm>
#include <cstdlib>

#include "daemon/core/baselines.h"

namespace uvd::sim {

SubgoalScore& SubgoalScore::operator+=(const SubgoalScore& other) {
  ground_truth += other.ground_truth;
  hits += other.hits;
  subgoals += other.subgoals;
  precise += other.precise;
  return *this;
}

double SubgoalScore::recall() const {
  return ground_truth > 0 ? static_cast<double>(hits) / ground_truth : 0.0;
}

double SubgoalScore::precision() const {
  return subgoals > 0 ? static_cast<double>(precise) / subgoals : 0.0;
}

double SubgoalScore::subgoals_per_subtask() const {
  return ground_truth > 0 ? static_cast<double>(subgoals) / ground_truth : 0.0;
}

SubgoalScore score_subgoals(const std::vector<int>& subgoals, const std::vector<int>& ground_truth,
                            int tolerance) {
  SubgoalScore score;
  score.ground_truth = static_cast<int>(ground_truth.size());
  score.subgoals = static_cast<int>(subgoals.size());
  const auto near = [tolerance](int a, int b) { return std::abs(a - b) <= tolerance; };
  for (int g : ground_truth) {
    score.hits += std::any_of(subgoals.begin(), subgoals.end(), [&](int s) { return near(s, g); });
  }
  for (int s : subgoals) {
    score.precise +=
        std::any_of(ground_truth.begin(), ground_truth.end(), [&](int g) { return near(s, g); });
  }
  return score;
}

EpisodeQuality evaluate_episode(const Episode& episode, encode::Encoder& encoder,
                                const DecomposeParams& params, int tolerance) {
  EpisodeQuality q;
  const Embeddings embeddings = encoder.encode(episode.frames);
  const int frames = episode.size();
  q.ground_truth = episode.completion_frames();
  q.uvd = decompose(embeddings, params);
  const int count = static_cast<int>(q.uvd.size());
  q.equal = equally_spaced_subgoals(frames, count);
  q.random = random_subgoals(frames, count, episode.seed);
  q.uvd_score = score_subgoals(q.uvd, q.ground_truth, tolerance);
  q.equal_score = score_subgoals(q.equal, q.ground_truth, tolerance);
  q.random_score = score_subgoals(q.random, q.ground_truth, tolerance);
  return q;
}

}  // namespace uvd::sim
