/// @file Parsing of `--method` and the shared decomposition JSON.

#include "clients/cli/subgoal_method.h"

#include <CLI/CLI.hpp>
#include <stdexcept>

#include "clients/cli/commands.h"
#include "daemon/core/baselines.h"
#include "daemon/io/npy.h"

namespace uvd::cli {

SubgoalMethod parse_subgoal_method(const std::string& text) {
  try {
    return uvd::parse_subgoal_method(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--method: ") + e.what());
  }
}

void add_method_option(CLI::App& command, std::string& method) {
  command
      .add_option("--method", method,
                  "uvd | final | equal:N | uniform:W | random:N[:SEED] (near:W = uniform:W)")
      ->capture_default_str();
}

nlohmann::json params_json(const DecomposeParams& params, const SubgoalMethod& method) {
  nlohmann::json json = {
      {"method", method.text},
      {"min_interval", params.min_interval},
      {"gamma", params.gamma},
      {"window", params.window ? nlohmann::json(*params.window) : nlohmann::json()},
      {"normalize", params.normalize}};
  if (method.kind == SubgoalMethod::Kind::kRandom) json["seed"] = method.seed;
  return json;
}

nlohmann::json decomposition_json(const std::vector<int>& subgoals, int num_frames, int dim,
                                  const DecomposeParams& params, const SubgoalMethod& method) {
  nlohmann::json json;
  json["subgoals"] = subgoals;
  json["budgets"] = budgets(subgoals);
  json["num_frames"] = num_frames;
  json["dim"] = dim;
  json["params"] = params_json(params, method);
  return json;
}

void write_labels_npy(const std::string& path, const std::vector<int>& subgoals, int num_frames) {
  const std::vector<int> labels = relabel(subgoals, num_frames);
  const std::vector<std::int32_t> data(labels.begin(), labels.end());
  io::write_npy(path, data.data(), {data.size()});
}

}  // namespace uvd::cli
