/// @file Baseline subgoal selections.

#include "daemon/core/baselines.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace uvd {
namespace {

void require_frames(int num_frames) {
  if (num_frames <= 0) throw std::invalid_argument("embeddings: no frames (L = 0)");
}

void require_positive(const char* field, int value) {
  if (value < 1) {
    throw std::invalid_argument(std::string(field) + ": must be >= 1, got " +
                                std::to_string(value));
  }
}

// Sorted, unique, within [0, L-1], ending with the final frame.
std::vector<int> finish(std::vector<int> frames, int num_frames) {
  frames.push_back(num_frames - 1);
  frames.erase(
      std::remove_if(frames.begin(), frames.end(), [&](int f) { return f < 0 || f >= num_frames; }),
      frames.end());
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

}  // namespace

std::vector<int> final_goal_subgoals(int num_frames) {
  require_frames(num_frames);
  return {num_frames - 1};
}

std::vector<int> equally_spaced_subgoals(int num_frames, int count) {
  require_frames(num_frames);
  require_positive("equal: N", count);
  count = std::min(count, num_frames);
  std::vector<int> frames;
  for (int k = 1; k <= count; ++k) {
    frames.push_back(static_cast<int>((static_cast<long long>(k) * num_frames) / count) - 1);
  }
  return finish(std::move(frames), num_frames);
}

std::vector<int> near_future_subgoals(int num_frames, int every) {
  require_frames(num_frames);
  require_positive("near: K", every);
  std::vector<int> frames;
  for (int f = every - 1; f < num_frames; f += every) frames.push_back(f);
  return finish(std::move(frames), num_frames);
}

std::vector<int> random_subgoals(int num_frames, int count, std::uint64_t seed) {
  require_frames(num_frames);
  require_positive("random: N", count);
  // N subgoals in all: N-1 distinct random frames before the final one, plus the final frame.
  const int picks = std::min(count - 1, num_frames - 1);
  std::vector<int> pool(num_frames - 1);
  std::iota(pool.begin(), pool.end(), 0);
  std::mt19937_64 rng(seed);
  for (int k = 0; k < picks; ++k) {
    const auto span = static_cast<std::uint64_t>(pool.size() - k);
    std::swap(pool[k], pool[k + static_cast<int>(rng() % span)]);
  }
  pool.resize(picks);
  return finish(std::move(pool), num_frames);
}

std::vector<int> oracle_subgoals(int num_frames, const std::vector<int>& completions) {
  require_frames(num_frames);
  return finish(completions, num_frames);
}

std::optional<int> parse_uniform_window(const std::string& text) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  if (colon == std::string::npos || (name != "uniform" && name != "near")) return std::nullopt;
  const std::string w = text.substr(colon + 1);
  const bool digits = !w.empty() && w.size() <= 9 &&
                      std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; });
  const long value = digits ? std::stol(w) : 0;
  if (value < 1 || value > 100000000)
    throw std::invalid_argument("the window W must be an integer between 1 and 100000000, got '" +
                                w + "'");
  return static_cast<int>(value);
}

}  // namespace uvd
