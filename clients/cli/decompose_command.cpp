/// @file `uvd decompose`: subgoals of one demonstration from its embeddings.

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "clients/cli/commands.h"
#include "clients/cli/subgoal_method.h"
#include "daemon/core/decompose.h"
#include "daemon/io/npy.h"

namespace uvd::cli {
namespace {

struct DecomposeOptions {
  std::string embeddings_path;
  DecomposeParams params;
  int window = 0;  // 0 = unset
  std::string method = "uvd";
  std::string json_path;
  std::string labels_path;
};

void write_json(const std::string& path, const nlohmann::json& json) {
  if (path == "-") {
    std::cout << json.dump(2) << "\n";
    return;
  }
  std::ofstream out(path);
  if (!out) throw InputError("--json: cannot open '" + path + "' for writing");
  out << json.dump(2) << "\n";
}

void write_labels(const std::string& path, const std::vector<int>& subgoals, int num_frames) {
  const std::vector<int> labels = relabel(subgoals, num_frames);
  const std::vector<std::int32_t> data(labels.begin(), labels.end());
  try {
    io::write_npy(path, data.data(), {data.size()});
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--labels: ") + e.what());
  }
}

void run(const DecomposeOptions& options) {
  DecomposeParams params = options.params;
  if (options.window > 0) params.window = options.window;
  const SubgoalMethod method = parse_subgoal_method(options.method);

  io::NpyEmbeddings embeddings;
  try {
    embeddings = io::read_embeddings_npy(options.embeddings_path);
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--embeddings: ") + e.what());
  }
  const auto [num_frames, dim] = std::visit(
      [](const auto& m) { return std::pair<int, int>(int(m.rows()), int(m.cols())); }, embeddings);

  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> subgoals =
      std::visit([&](const auto& m) { return select_subgoals(method, m, params); }, embeddings);
  const double decompose_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json json = decomposition_json(subgoals, num_frames, dim, params, method);
  json["timing_ms"] = {{"decompose", decompose_ms}};
  if (!options.labels_path.empty()) write_labels(options.labels_path, subgoals, num_frames);
  if (!options.json_path.empty()) {
    write_json(options.json_path, json);
  } else {
    std::cout << num_frames << " frames x " << dim << " dims -> " << subgoals.size()
              << " subgoals:";
    for (int g : subgoals) std::cout << " " << g;
    std::cout << "  (" << decompose_ms << " ms)\n";
  }
}

}  // namespace

void add_decompose_command(CLI::App& app) {
  auto options = std::make_shared<DecomposeOptions>();
  CLI::App* command =
      app.add_subcommand("decompose", "Find the subgoals of one demonstration (offline)");
  command
      ->add_option("--embeddings", options->embeddings_path,
                   "Embeddings .npy: float32 or float64, shape (frames, dims), C order")
      ->required()
      ->check(CLI::ExistingFile);
  command
      ->add_option("--min-interval", options->params.min_interval,
                   "Minimal frames between subgoals (m)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--gamma", options->params.gamma, "RBF bandwidth of the smoother, 1/frame^2")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--window", options->window,
                   "Look back at most this many frames per iteration (unset: whole prefix)")
      ->check(CLI::PositiveNumber);
  command->add_flag("--normalize", options->params.normalize,
                    "Divide each distance curve by its value at the segment start");
  command
      ->add_option("--method", options->method, "uvd | final | equal:N | near:K | random:N[:SEED]")
      ->capture_default_str();
  command->add_option("--json", options->json_path, "Write the result as JSON here ('-': stdout)");
  command->add_option("--labels", options->labels_path,
                      "Write the subgoal index of every frame here (int32 .npy)");
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
