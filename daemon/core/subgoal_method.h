#pragma once
/// @file The subgoal selection methods by name (UVD or one of the baselines), one parser shared
/// by `uvd --method` and the Python module's decompose(method=...).

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/core/baselines.h"
#include "daemon/core/decompose.h"

namespace uvd {

/// A parsed method name.
struct SubgoalMethod {
  /// Which selection.
  enum class Kind { kUvd, kFinal, kEqual, kUniform, kRandom } kind = Kind::kUvd;
  int count = 0;           ///< N for equal/random, W for uniform.
  std::uint64_t seed = 0;  ///< Seed for random.
  std::string text;        ///< The original spelling, echoed in JSON.
};

/// Parses `uvd | final | equal:N | uniform:W | random:N[:SEED]` (uniform:W, a subgoal every W
/// frames, is the name uvd-policy's --labels/--goals use; `near:W` is accepted as its alias);
/// throws std::invalid_argument saying what is wrong (the caller names its option).
SubgoalMethod parse_subgoal_method(const std::string& text);

/// Applies the method to L x D embeddings.
template <typename Matrix>
std::vector<int> select_subgoals(const SubgoalMethod& method, const Matrix& embeddings,
                                 const DecomposeParams& params) {
  const int frames = static_cast<int>(embeddings.rows());
  switch (method.kind) {
    case SubgoalMethod::Kind::kFinal:
      return final_goal_subgoals(frames);
    case SubgoalMethod::Kind::kEqual:
      return equally_spaced_subgoals(frames, method.count);
    case SubgoalMethod::Kind::kUniform:
      return near_future_subgoals(frames, method.count);
    case SubgoalMethod::Kind::kRandom:
      return random_subgoals(frames, method.count, method.seed);
    case SubgoalMethod::Kind::kUvd:
      break;
  }
  return decompose(embeddings, params);
}

}  // namespace uvd
