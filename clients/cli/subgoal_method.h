#pragma once
/// @file The `--method` option shared by the CLI commands: UVD or one of the baselines (the
/// names are the core's, daemon/core/subgoal_method.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/core/subgoal_method.h"

namespace CLI {
class App;
}

namespace uvd::cli {

/// Parses a `--method` value (uvd::parse_subgoal_method); throws InputError naming --method.
SubgoalMethod parse_subgoal_method(const std::string& text);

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
