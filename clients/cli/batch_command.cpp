/// @file `uvd batch manifest|run|summary`: embeddings, subgoals and labels for a whole dataset,
/// in shards that Slurm job arrays or Kubernetes Indexed Jobs run in parallel.
///
/// Layout of --out: episodes/ID/ holds one episode's outputs (embeddings.npy and its
/// embeddings.encoder.json, labels.npy, decomposition.json, report/ on request) and its
/// record.json (status, reason, frames, subgoals, the configuration, shard, timings); it is
/// written in a temporary folder and renamed into place, so it is there whole or not at all.
/// shards/shard-I-of-N.json records each run; summary writes index.json and index.csv.

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "clients/cli/batch_manifest.h"
#include "clients/cli/commands.h"
#include "clients/cli/frame_input.h"
#include "clients/cli/subgoal_method.h"
#include "clients/term/progress_bar.h"
#include "daemon/bus/bus.h"
#include "daemon/core/decompose.h"
#include "daemon/options/decompose_options.h"
#include "daemon/options/option_table.h"
#include "daemon/report/decomposition_report.h"

namespace uvd::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRecordFile = "record.json";
constexpr int kThumbnailSide = 480;

struct BatchOptions {
  std::string manifest;
  std::string out;
  std::string shard = "0/1";
  int min_interval = 0;  // the decomposition options: defaults and bounds from the core
  double gamma = 0;
  int window = 0;
  bool normalize = false;
  std::string method = "uvd";
  EncoderChoice encoder;
  std::int64_t max_pixels = proto::DecodeLimits{}.max_pixels;
  bool report = false;
  bool quiet = false;
  std::string scan_dir;  // manifest: the folder to scan
};

constexpr uvd::options::DecomposeFields<BatchOptions> kDecomposeFields{
    &BatchOptions::min_interval, &BatchOptions::gamma, &BatchOptions::window,
    &BatchOptions::normalize};

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not valid JSON ({})", path.string(), e.what()));
  }
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
}

// Writes `text` to `path` through a temporary file and a rename.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path partial = path.string() + fmt::format(".partial-{}", ::getpid());
  write_file(partial, text);
  fs::rename(partial, path);
}

// What makes outputs comparable: the encoder's identity and every decomposition setting.
nlohmann::json batch_config(const encode::Encoder& encoder, const DecomposeParams& params,
                            const SubgoalMethod& method) {
  return {{"encoder_fingerprint", encoder.fingerprint()},
          {"dim", encoder.dim()},
          {"params", params_json(params, method)}};
}

struct EpisodeResult {
  nlohmann::json record;
  int frames = 0;
};

// Encodes and decomposes one episode into `dir` (which exists and is empty).
EpisodeResult process_episode(const ManifestEntry& entry, const fs::path& dir,
                              const BatchOptions& options, encode::Encoder& encoder,
                              const DecomposeParams& params, const SubgoalMethod& method,
                              const std::function<void(int)>& on_frames) {
  const std::int64_t start = bus::steady_ns();
  FrameInputOptions input;
  (fs::is_directory(entry.source) ? input.frames : input.video) = entry.source;
  input.fps = entry.fps.value_or(0);
  input.max_pixels = options.max_pixels;
  const auto source = open_frame_input(input);
  encode::PipelineOptions pipeline;
  pipeline.thumbnail_side = options.report ? kThumbnailSide : 0;
  pipeline.progress = [&](int done, std::optional<int>) { on_frames(done); };
  encode::EncodedFrames encoded = encode::encode_source(*source, encoder, pipeline);
  save_embeddings("episode " + entry.id, (dir / "embeddings.npy").string(), encoded, encoder,
                  *source);
  const int num_frames = static_cast<int>(encoded.embeddings.rows());
  const std::vector<int> subgoals = select_subgoals(method, encoded.embeddings, params);
  write_labels_npy((dir / "labels.npy").string(), subgoals, num_frames);
  nlohmann::json decomposition =
      decomposition_json(subgoals, num_frames, encoder.dim(), params, method);
  decomposition["id"] = entry.id;
  decomposition["source"] = entry.source;
  decomposition["encoder"] = encoder_json(encoder);
  decomposition["fps"] = source->fps() ? nlohmann::json(*source->fps()) : nlohmann::json();
  write_file(dir / "decomposition.json", decomposition.dump(2) + "\n");
  if (options.report) {
    report::DecompositionReport r;
    r.embeddings = encoded.embeddings;
    r.params = params;
    r.subgoals = subgoals;
    r.thumbnails = std::move(encoded.thumbnails);
    r.times = encoded.times;
    r.source = entry.source;
    r.encoder = encoder_json(encoder);
    report::write_decomposition_report((dir / "report").string(), r);
  }
  EpisodeResult result;
  result.frames = num_frames;
  result.record = {{"status", "ok"},
                   {"frames", num_frames},
                   {"subgoals", subgoals.size()},
                   {"timing_s",
                    {{"decode_preprocess", encoded.load_ms / 1000.0},
                     {"inference", encoded.encode_ms / 1000.0},
                     {"wall", bus::seconds_since(start)}}}};
  return result;
}

void run_batch(const BatchOptions& options) {
  const proto::Shard shard = parse_batch_shard(options.shard);
  const DecomposeParams params = uvd::options::decompose_params(options, kDecomposeFields);
  const SubgoalMethod method = parse_subgoal_method(options.method);
  const std::vector<ManifestEntry> manifest = read_manifest(options.manifest);
  const auto encoder = open_encoder(options.encoder);  // loaded once for the whole shard
  const nlohmann::json config = batch_config(*encoder, params, method);
  const fs::path episodes = fs::path(options.out) / "episodes";
  fs::create_directories(episodes);
  fs::create_directories(fs::path(options.out) / "shards");

  std::vector<const ManifestEntry*> mine;
  for (std::size_t i = 0; i < manifest.size(); ++i)
    if (owns(shard, i)) mine.push_back(&manifest[i]);
  term::ProgressBar bar(fmt::format("batch {}/{}", shard.index, shard.count),
                        !options.quiet && term::stderr_is_terminal(), "episodes", "episodes/s");
  const std::int64_t start = bus::steady_ns();
  int processed = 0, skipped = 0, failed = 0, done = 0;
  std::string first_failure;  // "ID: reason" of the first episode that failed
  long long frames = 0;
  for (const ManifestEntry* entry : mine) {
    const fs::path final_dir = episodes / entry->id;
    if (fs::exists(final_dir / kRecordFile)) {
      const nlohmann::json old = read_json(final_dir / kRecordFile);
      if (old.value("config", nlohmann::json()) != config)
        throw InputError(fmt::format(
            "--out {}: episode {} was made with another encoder or other parameters ({} vs "
            "{} now); use another --out",
            options.out, entry->id, old.value("config", nlohmann::json()).dump(), config.dump()));
      if (old.value("status", "") == "ok") {
        ++skipped;
        bar.update(++done, static_cast<int>(mine.size()));
        continue;
      }
    }
    const fs::path partial = episodes / fmt::format(".partial-{}-{}", entry->id, ::getpid());
    fs::remove_all(partial);
    fs::create_directories(partial);
    EpisodeResult result;
    try {
      result = process_episode(*entry, partial, options, *encoder, params, method, [&](int n) {
        bar.set_detail(fmt::format("{} frames of {}", n, entry->id));
        bar.update(done, static_cast<int>(mine.size()));
      });
      ++processed;
      frames += result.frames;
    } catch (const std::exception& e) {
      // A corrupt or unreadable episode is recorded and the shard goes on.
      fs::remove_all(partial);
      fs::create_directories(partial);
      result.record = {{"status", "failed"}, {"reason", e.what()}};
      ++failed;
      if (first_failure.empty()) first_failure = entry->id + ": " + e.what();
    }
    result.record["id"] = entry->id;
    result.record["source"] = entry->source;
    result.record["config"] = config;
    result.record["shard"] = fmt::format("{}/{}", shard.index, shard.count);
    write_file(partial / kRecordFile, result.record.dump(2) + "\n");
    fs::remove_all(final_dir);
    fs::rename(partial, final_dir);
    bar.update(++done, static_cast<int>(mine.size()));
  }
  bar.finish();
  const double wall = bus::seconds_since(start);
  const nlohmann::json summary = {{"shard", shard.index},
                                  {"count", shard.count},
                                  {"episodes", mine.size()},
                                  {"processed", processed},
                                  {"skipped", skipped},
                                  {"failed", failed},
                                  {"frames", frames},
                                  {"wall_s", wall},
                                  {"episodes_per_s", wall > 0 ? processed / wall : 0.0},
                                  {"frames_per_s", wall > 0 ? frames / wall : 0.0},
                                  {"encoder", encoder_json(*encoder)},
                                  {"config", config}};
  write_atomically(fs::path(options.out) / "shards" /
                       fmt::format("shard-{}-of-{}.json", shard.index, shard.count),
                   summary.dump(2) + "\n");
  std::cout << fmt::format(
      "batch shard {}/{}: {} episodes ({} processed, {} already done, {} failed), {} frames in "
      "{:.1f} s: {:.2f} episodes/s, {:.1f} frames/s\n",
      shard.index, shard.count, mine.size(), processed, skipped, failed, frames, wall,
      summary["episodes_per_s"].get<double>(), summary["frames_per_s"].get<double>());
  if (failed > 0)
    throw PartialFailure(
        kEpisodesFailedExit,
        fmt::format("{} of {} episodes of shard {}/{} failed (the first: {}); their record.json "
                    "says why, and a rerun tries them again",
                    failed, mine.size(), shard.index, shard.count, first_failure));
}

std::string csv_field(const nlohmann::json& value) {
  std::string text = value.is_string() ? value.get<std::string>()
                     : value.is_null() ? ""
                                       : value.dump();
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void run_summary(const BatchOptions& options) {
  const fs::path episodes = fs::path(options.out) / "episodes";
  if (!fs::is_directory(episodes))
    throw InputError(
        fmt::format("--out {}: no episodes/ folder (run `uvd batch run` first)", options.out));
  std::map<std::string, nlohmann::json> records;  // by id: sorted
  for (const auto& dir : fs::directory_iterator(episodes)) {
    if (!dir.is_directory() || dir.path().filename().string().front() == '.') continue;
    if (fs::exists(dir.path() / kRecordFile))
      records[dir.path().filename().string()] = read_json(dir.path() / kRecordFile);
  }
  if (records.empty()) throw InputError(fmt::format("--out {}: no episode record", options.out));
  const nlohmann::json config = records.begin()->second.value("config", nlohmann::json());
  for (const auto& [id, record] : records)
    if (record.value("config", nlohmann::json()) != config)
      throw InputError(fmt::format(
          "--out {}: episode {} was made with {} but episode {} with {}: outputs of different "
          "encoders or parameters are not merged",
          options.out, records.begin()->first, config.dump(), id,
          record.value("config", nlohmann::json()).dump()));
  std::vector<std::string> missing;
  if (!options.manifest.empty())
    for (const ManifestEntry& entry : read_manifest(options.manifest))
      if (!records.count(entry.id)) missing.push_back(entry.id);

  nlohmann::json index = nlohmann::json::array();
  std::string csv = "id,status,frames,subgoals,encoder_fingerprint,shard,wall_s,reason,source\n";
  int ok = 0;
  long long frames = 0;
  for (const auto& [id, record] : records) {
    const bool good = record.value("status", "") == "ok";
    ok += good;
    frames += record.value("frames", 0);
    const nlohmann::json wall =
        good ? record["timing_s"].value("wall", nlohmann::json()) : nlohmann::json();
    index.push_back({{"id", id},
                     {"status", record.value("status", "")},
                     {"frames", record.value("frames", nlohmann::json())},
                     {"subgoals", record.value("subgoals", nlohmann::json())},
                     {"encoder_fingerprint", config.value("encoder_fingerprint", "")},
                     {"shard", record.value("shard", "")},
                     {"wall_s", wall},
                     {"reason", record.value("reason", nlohmann::json())},
                     {"source", record.value("source", "")}});
    const nlohmann::json& row = index.back();
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{}\n", csv_field(row["id"]), csv_field(row["status"]),
                    csv_field(row["frames"]), csv_field(row["subgoals"]),
                    csv_field(row["encoder_fingerprint"]), csv_field(row["shard"]),
                    csv_field(row["wall_s"]), csv_field(row["reason"]), csv_field(row["source"]));
  }
  nlohmann::json shards = nlohmann::json::array();
  const fs::path shard_dir = fs::path(options.out) / "shards";
  if (fs::is_directory(shard_dir))
    for (const auto& file : fs::directory_iterator(shard_dir))
      if (file.path().extension() == ".json") shards.push_back(read_json(file.path()));
  const nlohmann::json out = {
      {"config", config},   {"episodes", index}, {"ok", ok},        {"failed", records.size() - ok},
      {"missing", missing}, {"frames", frames},  {"shards", shards}};
  write_atomically(fs::path(options.out) / "index.json", out.dump(2) + "\n");
  write_atomically(fs::path(options.out) / "index.csv", csv);
  std::cout << fmt::format(
      "summary: {} episodes ({} ok, {} failed), {} not yet processed, {} frames; {}/index.json "
      "and index.csv\n",
      records.size(), ok, records.size() - ok, missing.size(), frames, options.out);
  for (const auto& s : shards)
    std::cout << fmt::format(
        "  shard {}/{}: {} processed in {:.1f} s, {:.2f} episodes/s, {:.1f} "
        "frames/s\n",
        s.value("shard", 0), s.value("count", 1), s.value("processed", 0), s.value("wall_s", 0.0),
        s.value("episodes_per_s", 0.0), s.value("frames_per_s", 0.0));
}

void run_manifest(const BatchOptions& options) {
  const std::vector<ManifestEntry> entries = scan_episodes(options.scan_dir);
  if (options.manifest.empty() || options.manifest == "-") {
    write_manifest(std::cout, entries);
  } else {
    std::ostringstream text;
    write_manifest(text, entries);
    write_atomically(options.manifest, text.str());
  }
  std::cerr << fmt::format("manifest: {} episodes under {}\n", entries.size(), options.scan_dir);
}

}  // namespace

void add_batch_command(CLI::App& app) {
  const auto decompose_table = uvd::options::decompose_options(kDecomposeFields);
  auto options = std::make_shared<BatchOptions>(uvd::options::default_config(decompose_table));
  CLI::App* command =
      app.add_subcommand("batch", "Embeddings, subgoals and labels for a whole dataset, in shards");
  command->require_subcommand(1);

  CLI::App* manifest = command->add_subcommand(
      "manifest", "Write a manifest of every video and frames folder under DIR");
  manifest->add_option("DIR", options->scan_dir, "Folder to scan (e.g. a uvd-sim dataset)")
      ->required();
  manifest->add_option("--out", options->manifest, "Manifest to write ('-' or unset: stdout)");
  manifest->callback([options] { run_manifest(*options); });

  CLI::App* run = command->add_subcommand(
      "run", "Process this shard's episodes (episode i goes to shard i mod N)");
  run->add_option("--manifest", options->manifest, "Manifest: SOURCE<TAB>ID[<TAB>FPS] per line")
      ->required();
  run->add_option("--out", options->out, "Output folder (shared by all shards)")->required();
  run->add_option("--shard", options->shard, "This run's shard I/N")->capture_default_str();
  add_encoder_options(run, options->encoder);
  uvd::options::add_options(*run, *options, decompose_table);
  add_method_option(*run, options->method);
  run->add_option("--max-pixels", options->max_pixels, "Refuse frames larger than this")
      ->capture_default_str();
  run->add_flag("--report", options->report, "Also write each episode's report PNGs");
  run->add_flag("--quiet", options->quiet, "No progress bar on stderr");
  run->callback([options] { run_batch(*options); });

  CLI::App* summary =
      command->add_subcommand("summary", "Merge the shards' records into index.json and index.csv");
  summary->add_option("--out", options->out, "Output folder of the runs")->required();
  summary->add_option("--manifest", options->manifest, "Also list the episodes not yet processed");
  summary->callback([options] { run_summary(*options); });
}

}  // namespace uvd::cli
