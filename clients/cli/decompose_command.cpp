/// @file `uvd decompose`: subgoals of one demonstration from its embeddings, a video or frames.

#include <fmt/format.h>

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
#include "clients/cli/frame_input.h"
#include "clients/cli/subgoal_method.h"
#include "daemon/bus/bus.h"
#include "daemon/core/decompose.h"
#include "daemon/io/npy.h"
#include "daemon/options/decompose_options.h"
#include "daemon/options/option_table.h"
#include "daemon/report/decomposition_report.h"

namespace uvd::cli {
namespace {

struct DecomposeOptions {
  std::string embeddings_path;
  int min_interval = 0;  // the decomposition options: defaults and bounds from the core
  double gamma = 0;
  int window = 0;  // 0 = unset
  bool normalize = false;
  std::string method = "uvd";
  std::string json_path;
  std::string labels_path;
  std::string csv_path;
  FrameInputOptions input;
  EncoderChoice encoder;
  std::string save_embeddings_path;
  std::string report_dir;
  bool quiet = false;
};

constexpr uvd::options::DecomposeFields<DecomposeOptions> kDecomposeFields{
    &DecomposeOptions::min_interval, &DecomposeOptions::gamma, &DecomposeOptions::window,
    &DecomposeOptions::normalize};

/// Longer side of the frames kept for subgoals.png.
constexpr int kThumbnailSide = 480;

/// The demonstration to decompose, from --embeddings or from frames through an encoder.
struct Demonstration {
  io::NpyEmbeddings embeddings;
  nlohmann::json encoder = nullptr;  // identity, when known
  nlohmann::json fps = nullptr;
  std::vector<std::optional<double>> times;
  std::vector<cv::Mat> thumbnails;
  std::string source;
  double load_ms = 0;
  double encode_ms = 0;
};

Demonstration load_embeddings(const std::string& path) {
  Demonstration demo;
  demo.source = path;
  const std::int64_t start = bus::steady_ns();
  try {
    demo.embeddings = io::read_embeddings_npy(path);
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--embeddings: ") + e.what());
  }
  demo.load_ms = bus::ms_since(start);
  // Written by --save-embeddings / uvd embed: which encoder made them, and when frames were.
  EmbeddingsMeta meta = read_embeddings_meta("--embeddings", path);
  demo.encoder = std::move(meta.encoder);
  demo.fps = std::move(meta.fps);
  demo.times = std::move(meta.times);
  return demo;
}

Demonstration encode_frames(const DecomposeOptions& options) {
  auto encoder = open_encoder(options.encoder);
  auto source = open_frame_input(options.input);
  encode::EncodedFrames encoded = encode_input(options.input, *source, *encoder, options.quiet,
                                               options.report_dir.empty() ? 0 : kThumbnailSide);
  if (!options.save_embeddings_path.empty())
    save_embeddings("--save-embeddings", options.save_embeddings_path, encoded, *encoder, *source);
  Demonstration demo;
  demo.source = source->description();
  demo.encoder = encoder_json(*encoder);
  if (source->fps()) demo.fps = *source->fps();
  demo.times = std::move(encoded.times);
  demo.thumbnails = std::move(encoded.thumbnails);
  demo.load_ms = encoded.load_ms;
  demo.encode_ms = encoded.encode_ms;
  demo.embeddings = std::move(encoded.embeddings);
  return demo;
}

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
  try {
    write_labels_npy(path, subgoals, num_frames);
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--labels: ") + e.what());
  }
}

// Time of frame `i` in seconds: the source's, else i / fps; empty if neither is known.
std::string frame_time(const Demonstration& demo, int i) {
  if (static_cast<std::size_t>(i) < demo.times.size() && demo.times[i])
    return fmt::format("{:.6f}", *demo.times[i]);
  if (demo.fps.is_number() && demo.fps.get<double>() > 0)
    return fmt::format("{:.6f}", i / demo.fps.get<double>());
  return "";
}

// One row per subgoal segment, as PySceneDetect lists scenes: segment k runs from the frame
// after subgoal k - 1 to subgoal k, both included, so its length is the budget.
void write_csv(const std::string& path, const std::vector<int>& subgoals,
               const Demonstration& demo) {
  std::ofstream out(path);
  if (!out) throw InputError("--csv: cannot open '" + path + "' for writing");
  out << "segment,start_frame,end_frame,start_time_s,end_time_s,budget\n";
  const std::vector<int> b = budgets(subgoals);
  int start = 0;
  for (std::size_t k = 0; k < subgoals.size(); ++k) {
    out << k << ',' << start << ',' << subgoals[k] << ',' << frame_time(demo, start) << ','
        << frame_time(demo, subgoals[k]) << ',' << b[k] << '\n';
    start = subgoals[k] + 1;
  }
  if (!out) throw InputError("--csv: cannot write '" + path + "'");
}

void run(const DecomposeOptions& options) {
  const DecomposeParams params = uvd::options::decompose_params(options, kDecomposeFields);
  const SubgoalMethod method = parse_subgoal_method(options.method);

  const bool from_frames = has_frame_input(options.input);
  if (from_frames == !options.embeddings_path.empty())
    throw InputError("give exactly one of --embeddings, --video or --frames");
  if (!from_frames && !options.save_embeddings_path.empty())
    throw InputError("--save-embeddings needs --video or --frames");
  Demonstration demo =
      from_frames ? encode_frames(options) : load_embeddings(options.embeddings_path);
  const io::NpyEmbeddings& embeddings = demo.embeddings;
  const auto [num_frames, dim] = std::visit(
      [](const auto& m) { return std::pair<int, int>(int(m.rows()), int(m.cols())); }, embeddings);

  const std::int64_t start = bus::steady_ns();
  const std::vector<int> subgoals =
      std::visit([&](const auto& m) { return select_subgoals(method, m, params); }, embeddings);
  const double decompose_ms = bus::ms_since(start);

  nlohmann::json json = decomposition_json(subgoals, num_frames, dim, params, method);
  json["encoder"] = demo.encoder;
  json["fps"] = demo.fps;
  json["timing_ms"] = {
      {"load", demo.load_ms}, {"encode", demo.encode_ms}, {"decompose", decompose_ms}};
  if (!options.report_dir.empty()) {
    report::DecompositionReport r;
    r.embeddings =
        std::visit([](const auto& m) { return Embeddings(m.template cast<float>()); }, embeddings);
    r.params = params;
    r.subgoals = subgoals;
    r.thumbnails = std::move(demo.thumbnails);
    r.times = demo.times;
    r.source = demo.source;
    r.encoder = demo.encoder;
    r.extra = {{"method", options.method}, {"fps", demo.fps}, {"timing_ms", json["timing_ms"]}};
    try {
      const report::ReportFiles files = report::write_decomposition_report(options.report_dir, r);
      json["report"] = {
          {"curves", files.curves_png},
          {"subgoals", files.subgoals_png.empty() ? nlohmann::json(nullptr)
                                                  : nlohmann::json(files.subgoals_png)},
          {"json", files.report_json}};
    } catch (const std::runtime_error& e) {
      throw InputError(std::string("--report: ") + e.what());
    }
  }
  if (!options.labels_path.empty()) write_labels(options.labels_path, subgoals, num_frames);
  if (!options.csv_path.empty()) write_csv(options.csv_path, subgoals, demo);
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
  const auto decompose_table = uvd::options::decompose_options(kDecomposeFields);
  auto options = std::make_shared<DecomposeOptions>(uvd::options::default_config(decompose_table));
  CLI::App* command =
      app.add_subcommand("decompose", "Find the subgoals of one demonstration (offline)");
  command
      ->add_option("--embeddings", options->embeddings_path,
                   "Embeddings .npy: float32 or float64, shape (frames, dims), C order")
      ->check(CLI::ExistingFile);
  add_frame_input_options(command, options->input);
  add_encoder_options(command, options->encoder);
  command->add_option("--save-embeddings", options->save_embeddings_path,
                      "With --video/--frames: also write the embeddings (.npy + .encoder.json)");
  command->add_option("--report", options->report_dir,
                      "Write curves.png, subgoals.png (frames only) and report.json here");
  command->add_flag("--quiet", options->quiet, "No progress bar on stderr");
  uvd::options::add_options(*command, *options, decompose_table);
  add_method_option(*command, options->method);
  command->add_option("--json", options->json_path, "Write the result as JSON here ('-': stdout)");
  command->add_option("--labels", options->labels_path,
                      "Write the subgoal index of every frame here (int32 .npy)");
  command->add_option("--csv", options->csv_path,
                      "Write one row per subgoal segment here: segment, start_frame, end_frame, "
                      "start_time_s, end_time_s (empty without frame times or fps), budget");
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
