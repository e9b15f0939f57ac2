#pragma once
/// @file The `--method` choice shared by the CLI commands: UVD or one of the baselines.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/core/baselines.h"
#include "daemon/core/decompose.h"

namespace CLI {
class App;
}

namespace uvd::cli {

/// A parsed `--method` value.
struct SubgoalMethod {
  /// Which selection.
  enum class Kind { kUvd, kFinal, kEqual, kUniform, kRandom } kind = Kind::kUvd;
  int count = 0;           ///< N for equal/random, W for uniform.
  std::uint64_t seed = 0;  ///< Seed for random.
  std::string text;        ///< The original spelling, echoed in JSON.
};

/// Parses `uvd | final | equal:N | uniform:W | random:N[:SEED]` (uniform:W, a subgoal every W
/// frames, is the name uvd-policy's --labels/--goals use; `near:W` is accepted as its alias);
/// throws InputError naming --method.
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

/// Adds the `--method` option (stored as text in `method`; parse it with
/// parse_subgoal_method()).
void add_method_option(CLI::App& command, std::string& method);

/// The "params" object of a decomposition result: the method and every decomposition setting.
nlohmann::json params_json(const DecomposeParams& params, const SubgoalMethod& method);

/// The JSON keys every decomposition result carries: subgoals, budgets, num_frames, dim, params.
nlohmann::json decomposition_json(const std::vector<int>& subgoals, int num_frames, int dim,
                                  const DecomposeParams& params, const SubgoalMethod& method);

/// Writes the subgoal index of every frame (int32 .npy of num_frames values); throws
/// io::NpyError naming the file.
void write_labels_npy(const std::string& path, const std::vector<int>& subgoals, int num_frames);

}  // namespace uvd::cli
