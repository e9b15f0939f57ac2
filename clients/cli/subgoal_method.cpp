/// @file Parsing of `--method` and the shared decomposition JSON.

#include "clients/cli/subgoal_method.h"

#include <CLI/CLI.hpp>
#include <cstdint>
#include <stdexcept>

#include "clients/cli/commands.h"
#include "daemon/core/baselines.h"
#include "daemon/io/npy.h"

namespace uvd::cli {
namespace {

// A whole non-negative number, or an InputError naming --method.
std::uint64_t parse_number(const std::string& text, const std::string& what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 18) {
    throw InputError("--method: " + what + " must be a whole number, got '" + text + "'");
  }
  return std::stoull(text);
}

int parse_count(const std::string& text, const std::string& what) {
  const std::uint64_t value = parse_number(text, what);
  if (value < 1 || value > 100000000) {
    throw InputError("--method: " + what + " must be between 1 and 100000000, got " + text);
  }
  return static_cast<int>(value);
}

}  // namespace

SubgoalMethod parse_subgoal_method(const std::string& text) {
  SubgoalMethod method;
  method.text = text;
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (name == "uvd" || name == "final") {
    if (colon != std::string::npos) throw InputError("--method: '" + name + "' takes no argument");
    method.kind = name == "uvd" ? SubgoalMethod::Kind::kUvd : SubgoalMethod::Kind::kFinal;
  } else if (name == "equal") {
    method.kind = SubgoalMethod::Kind::kEqual;
    method.count = parse_count(rest, "N");
  } else if (name == "uniform" || name == "near") {
    // uniform:W (a subgoal every W frames), parsed by the core as uvd-policy's --labels does;
    // near:W is its old name here.
    method.kind = SubgoalMethod::Kind::kUniform;
    try {
      method.count = *parse_uniform_window(text);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--method: ") + e.what());
    }
  } else if (name == "random") {
    method.kind = SubgoalMethod::Kind::kRandom;
    const auto second = rest.find(':');
    method.count = parse_count(rest.substr(0, second), "N");
    if (second != std::string::npos) method.seed = parse_number(rest.substr(second + 1), "SEED");
  } else {
    throw InputError(
        "--method: unknown method '" + text +
        "'; expected uvd, final, equal:N, uniform:W (alias near:W) or random:N[:SEED]");
  }
  return method;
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
