/// @file `uvd decompose`: subgoals of one demonstration from its embeddings, a video, frames or
/// an LCM log, with PySceneDetect-style outputs (segment CSV, per-frame stats, clips, images).

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "clients/cli/commands.h"
#include "clients/cli/decompose_stats.h"
#include "clients/cli/frame_input.h"
#include "clients/cli/frame_selection.h"
#include "clients/cli/lcm_log_input.h"
#include "clients/cli/segment_files.h"
#include "clients/cli/subgoal_method.h"
#include "clients/cli/timecode.h"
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
  std::string stats_csv_path;
  std::string split_dir;
  int save_images = 0;
  std::string images_dir;
  FrameInputOptions input;
  FrameSelectionOptions selection;
  LcmLogOptions log;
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

/// The demonstration to decompose, from --embeddings, --lcm-log or frames through an encoder.
struct Demonstration {
  io::NpyEmbeddings embeddings;
  nlohmann::json encoder = nullptr;  // identity, when known
  nlohmann::json fps = nullptr;
  std::vector<std::optional<double>> times;  // per row
  std::vector<int> frames;                   // per row: the frame of the source it is
  FrameTimes frame_times;                    // every source frame of the range, skipped or not
  std::vector<cv::Mat> thumbnails;
  std::string source;
  std::string stem;  // names of clips and images
  // Reads the source's frames of the range again (clips, images); null for embeddings.
  std::function<std::unique_ptr<encode::FrameSource>()> reopen;
  nlohmann::json lcm_log = nullptr;
  double load_ms = 0;
  double encode_ms = 0;
};

// The first `n` frames, each its own row.
std::vector<int> identity_frames(int n) {
  std::vector<int> frames(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) frames[static_cast<std::size_t>(i)] = i;
  return frames;
}

// Keeps `rows` of `demo` (a selection over embeddings that have every frame as a row).
template <typename Matrix>
Matrix take_rows(const Matrix& m, const std::vector<int>& rows) {
  Matrix out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = m.row(rows[r]);
  return out;
}

// Applies --start/--end/--frame-skip to embeddings whose rows are the frames 0..L-1.
void select_rows(Demonstration& demo, const FrameSelection& selection) {
  const int num_rows = std::visit([](const auto& m) { return int(m.rows()); }, demo.embeddings);
  for (int i = 0; i < num_rows; ++i)
    demo.frame_times[demo.frames[static_cast<std::size_t>(i)]] =
        demo.times[static_cast<std::size_t>(i)];
  if (!selection.active()) return;
  const double fps = demo.fps.is_number() ? demo.fps.get<double>() : 0.0;
  const std::vector<int> rows = selected_rows(num_rows, demo.times, fps, selection);
  demo.embeddings = std::visit([&](const auto& m) { return io::NpyEmbeddings(take_rows(m, rows)); },
                               demo.embeddings);
  std::vector<std::optional<double>> times;
  std::vector<int> frames;
  FrameTimes in_range;
  for (const int r : rows) {
    times.push_back(demo.times[static_cast<std::size_t>(r)]);
    frames.push_back(demo.frames[static_cast<std::size_t>(r)]);
  }
  // The frames skipped between kept ones belong to the range; those before and after do not.
  for (const auto& [frame, time] : demo.frame_times)
    if (frame >= frames.front() && frame <= frames.back() + selection.skip) in_range[frame] = time;
  demo.times = std::move(times);
  demo.frames = std::move(frames);
  demo.frame_times = std::move(in_range);
}

// Per-row times of embeddings: the sidecar's where known, else index / fps.
std::vector<std::optional<double>> row_times(int num_rows,
                                             const std::vector<std::optional<double>>& known,
                                             double fps) {
  std::vector<std::optional<double>> times(static_cast<std::size_t>(num_rows));
  for (int i = 0; i < num_rows; ++i) {
    if (static_cast<std::size_t>(i) < known.size() && known[static_cast<std::size_t>(i)])
      times[static_cast<std::size_t>(i)] = known[static_cast<std::size_t>(i)];
    else if (fps > 0)
      times[static_cast<std::size_t>(i)] = i / fps;
  }
  return times;
}

Demonstration load_embeddings(const DecomposeOptions& options, const FrameSelection& selection) {
  const std::string& path = options.embeddings_path;
  Demonstration demo;
  demo.source = path;
  demo.stem = std::filesystem::path(path).stem().string();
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
  if (!demo.fps.is_number() && options.input.fps > 0) demo.fps = options.input.fps;
  const int num_rows = std::visit([](const auto& m) { return int(m.rows()); }, demo.embeddings);
  demo.times = row_times(num_rows, meta.times, demo.fps.is_number() ? demo.fps.get<double>() : 0);
  demo.frames = identity_frames(num_rows);
  select_rows(demo, selection);
  return demo;
}

// Encodes the frames `open` gives (selected), keeping what the outputs need.
Demonstration encode_source(const DecomposeOptions& options, const FrameSelection& selection,
                            std::function<std::unique_ptr<encode::FrameSource>()> open,
                            Demonstration demo) {
  auto encoder = open_encoder(options.encoder);
  auto times = std::make_shared<FrameTimes>();
  auto source = select_frames(open(), selection, true, times);
  encode::EncodedFrames encoded = encode_input(options.input, *source, *encoder, options.quiet,
                                               options.report_dir.empty() ? 0 : kThumbnailSide);
  if (!options.save_embeddings_path.empty())
    save_embeddings("--save-embeddings", options.save_embeddings_path, encoded, *encoder, *source);
  demo.source = source->description();
  demo.encoder = encoder_json(*encoder);
  if (source->fps()) demo.fps = *source->fps();
  if (!demo.fps.is_number() && options.input.fps > 0) demo.fps = options.input.fps;
  demo.times = std::move(encoded.times);
  demo.frames = std::move(encoded.indices);
  demo.frame_times = std::move(*times);
  demo.thumbnails = std::move(encoded.thumbnails);
  demo.load_ms = encoded.load_ms;
  demo.encode_ms = encoded.encode_ms;
  demo.embeddings = std::move(encoded.embeddings);
  demo.reopen = [open, selection] { return select_frames(open(), selection, false); };
  return demo;
}

Demonstration encode_frames(const DecomposeOptions& options, const FrameSelection& selection) {
  Demonstration demo;
  const std::filesystem::path input(options.input.video.empty() ? options.input.frames
                                                                : options.input.video);
  demo.stem = options.input.video.empty() ? input.filename().string() : input.stem().string();
  if (demo.stem.empty()) demo.stem = input.parent_path().filename().string();
  const FrameInputOptions input_options = options.input;
  return encode_source(
      options, selection, [input_options] { return open_frame_input(input_options); },
      std::move(demo));
}

Demonstration load_lcm_log(const DecomposeOptions& options, const FrameSelection& selection) {
  std::shared_ptr<const LoggedEpisode> episode = read_lcm_log(options.log);
  Demonstration demo;
  demo.stem = std::filesystem::path(options.log.path).stem().string() + "-" + options.log.stream;
  demo.lcm_log = {{"file", options.log.path},
                  {"stream", options.log.stream},
                  {"episode", episode->episode},
                  {"role", episode->demo ? "demo" : "live"}};
  if (episode->has_images()) {
    proto::DecodeLimits limits;
    limits.max_pixels = options.input.max_pixels;
    return encode_source(
        options, selection, [episode, limits] { return logged_frames(episode, limits); },
        std::move(demo));
  }
  if (!options.save_embeddings_path.empty())
    throw InputError("--save-embeddings: the log holds embeddings (frame_embedding_t), not frames");
  demo.source = episode->description;
  demo.encoder = {{"name", episode->encoder_name},
                  {"dim", episode->embeddings.cols()},
                  {"fingerprint", episode->encoder}};
  if (options.input.fps > 0) demo.fps = options.input.fps;
  demo.embeddings = episode->embeddings;
  for (std::size_t i = 0; i < episode->frame_indices.size(); ++i)
    demo.times.push_back(episode->time_s(i));
  demo.frames = episode->frame_indices;
  select_rows(demo, selection);
  return demo;
}

// An output that is a file, or standard output for "-".
class Output {
 public:
  Output(const std::string& option, const std::string& path) {
    if (path == "-") return;
    file_.open(path);
    if (!file_) throw InputError(option + ": cannot open '" + path + "' for writing");
  }
  std::ostream& stream() { return file_.is_open() ? file_ : std::cout; }

 private:
  std::ofstream file_;
};

void write_labels(const std::string& path, const std::vector<int>& subgoals, int num_frames) {
  try {
    write_labels_npy(path, subgoals, num_frames);
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--labels: ") + e.what());
  }
}

std::string seconds_text(std::optional<double> t) { return t ? fmt::format("{:.6f}", *t) : ""; }
std::string timecode_text(std::optional<double> t) { return t && *t >= 0 ? timecode(*t) : ""; }

// The time of source frame `frame`, or of the first known frame after it (a gap in a log).
std::optional<double> source_time(const Demonstration& demo, int frame) {
  const auto it = demo.frame_times.lower_bound(frame);
  return it == demo.frame_times.end() ? std::nullopt : it->second;
}

// One row per subgoal segment, as PySceneDetect lists scenes: segment k runs from the frame
// after subgoal k - 1 to subgoal k, both included (frames of the source; rows of the
// embeddings are the same without --start/--frame-skip), and its budget is in rows.
void write_csv(const std::string& path, const std::vector<int>& subgoals,
               const std::vector<SegmentRange>& ranges, const Demonstration& demo) {
  Output output("--csv", path);
  std::ostream& out = output.stream();
  out << "segment,start_frame,end_frame,start_time_s,end_time_s,budget,start_timecode,"
         "end_timecode\n";
  const std::vector<int> b = budgets(subgoals);
  for (std::size_t k = 0; k < subgoals.size(); ++k) {
    const std::optional<double> start = source_time(demo, ranges[k].first_frame);
    const std::optional<double> end = demo.times[static_cast<std::size_t>(subgoals[k])];
    out << k << ',' << ranges[k].first_frame << ',' << ranges[k].last_frame << ','
        << seconds_text(start) << ',' << seconds_text(end) << ',' << b[k] << ','
        << timecode_text(start) << ',' << timecode_text(end) << '\n';
  }
  if (!out) throw InputError("--csv: cannot write '" + path + "'");
}

void write_stats(const std::string& path, const Demonstration& demo, const DecomposeParams& params,
                 const std::vector<int>& subgoals) {
  Output output("--stats-csv", path);
  const Embeddings e = std::visit(
      [](const auto& m) { return Embeddings(m.template cast<float>()); }, demo.embeddings);
  write_stats_csv(output.stream(), e, params, subgoals, demo.frames, demo.times);
  if (!output.stream()) throw InputError("--stats-csv: cannot write '" + path + "'");
}

// The frame rate of the clips: the source's (or --fps), else from the frame times.
double clip_fps(const Demonstration& demo) {
  if (demo.fps.is_number() && demo.fps.get<double>() > 0) return demo.fps.get<double>();
  std::optional<double> first;
  std::optional<double> last;
  int count = 0;
  for (const auto& [frame, time] : demo.frame_times) {
    if (!time) continue;
    if (!first) first = time;
    last = time;
    ++count;
  }
  if (count >= 2 && *last > *first) return (count - 1) / (*last - *first);
  throw InputError("--split-video: the frame rate is unknown: give --fps");
}

nlohmann::json write_segment_outputs(const DecomposeOptions& options, const Demonstration& demo,
                                     const std::vector<SegmentRange>& ranges) {
  if (!demo.reopen)
    throw InputError(options.split_dir.empty()
                         ? "--save-images: needs frames (--video, --frames or an --lcm-log of "
                           "frames), not embeddings"
                         : "--split-video: needs frames (--video, --frames or an --lcm-log of "
                           "frames), not embeddings");
  SegmentFilesOptions files_options;
  files_options.split_dir = options.split_dir;
  files_options.num_images = options.save_images;
  files_options.images_dir = options.images_dir.empty() ? options.split_dir : options.images_dir;
  files_options.stem = demo.stem;
  if (!options.split_dir.empty()) files_options.fps = clip_fps(demo);
  auto source = demo.reopen();
  const SegmentFiles files = write_segment_files(*source, ranges, files_options);
  nlohmann::json json;
  if (!options.split_dir.empty()) json["clips"] = files.clips;
  if (options.save_images > 0) {
    json["images"] = nlohmann::json::array();
    for (const auto& image : files.images)
      json["images"].push_back(
          {{"segment", image.segment}, {"frame", image.frame}, {"path", image.path}});
  }
  return json;
}

void check_outputs(const DecomposeOptions& options) {
  int to_stdout = 0;
  for (const auto* path : {&options.json_path, &options.csv_path, &options.stats_csv_path})
    to_stdout += *path == "-";
  if (to_stdout > 1)
    throw InputError("--json, --csv, --stats-csv: only one of them can be '-' (standard output)");
  if (options.save_images > 0 && options.images_dir.empty() && options.split_dir.empty())
    throw InputError("--save-images: give --images-dir DIR (or --split-video DIR) for the images");
  if (!options.images_dir.empty() && options.save_images == 0)
    throw InputError("--images-dir: give --save-images N too");
  const bool from_log = !options.log.path.empty();
  if (!from_log && (!options.log.stream.empty() || !options.log.episode.empty() ||
                    !options.log.bot_core_channel.empty()))
    throw InputError("--stream, --episode, --bot-core: only with --lcm-log");
}

void run(const DecomposeOptions& options) {
  const DecomposeParams params = uvd::options::decompose_params(options, kDecomposeFields);
  const SubgoalMethod method = parse_subgoal_method(options.method);
  const FrameSelection selection = parse_frame_selection(options.selection);
  check_outputs(options);

  const bool from_frames = has_frame_input(options.input);
  const bool from_log = !options.log.path.empty();
  if (int(from_frames) + int(from_log) + int(!options.embeddings_path.empty()) != 1)
    throw InputError("give exactly one of --embeddings, --video, --frames or --lcm-log");
  if (!options.save_embeddings_path.empty() && !options.embeddings_path.empty())
    throw InputError("--save-embeddings needs --video, --frames or --lcm-log");
  Demonstration demo = from_frames ? encode_frames(options, selection)
                       : from_log  ? load_lcm_log(options, selection)
                                   : load_embeddings(options, selection);
  const io::NpyEmbeddings& embeddings = demo.embeddings;
  const auto [num_frames, dim] = std::visit(
      [](const auto& m) { return std::pair<int, int>(int(m.rows()), int(m.cols())); }, embeddings);

  const std::int64_t start = bus::steady_ns();
  const std::vector<int> subgoals =
      std::visit([&](const auto& m) { return select_subgoals(method, m, params); }, embeddings);
  const double decompose_ms = bus::ms_since(start);
  std::vector<int> subgoal_frames;
  for (const int g : subgoals) subgoal_frames.push_back(demo.frames[static_cast<std::size_t>(g)]);
  const std::vector<SegmentRange> ranges = segment_ranges(subgoal_frames, demo.frames.front());

  nlohmann::json json = decomposition_json(subgoals, num_frames, dim, params, method);
  json["subgoal_frames"] = subgoal_frames;
  json["encoder"] = demo.encoder;
  json["fps"] = demo.fps;
  if (!demo.lcm_log.is_null()) json["lcm_log"] = demo.lcm_log;
  if (selection.active())
    json["selection"] = {
        {"start_s", selection.start_s ? nlohmann::json(*selection.start_s) : nullptr},
        {"end_s", selection.end_s ? nlohmann::json(*selection.end_s) : nullptr},
        {"frame_skip", selection.skip},
        {"first_frame", demo.frames.front()},
        {"last_frame", demo.frames.back()}};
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
  if (!options.csv_path.empty()) write_csv(options.csv_path, subgoals, ranges, demo);
  if (!options.stats_csv_path.empty()) write_stats(options.stats_csv_path, demo, params, subgoals);
  if (!options.split_dir.empty() || options.save_images > 0)
    json.update(write_segment_outputs(options, demo, ranges));
  if (!options.json_path.empty()) {
    Output output("--json", options.json_path);
    output.stream() << json.dump(2) << "\n";
  } else if (options.csv_path != "-" && options.stats_csv_path != "-") {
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
  add_lcm_log_options(command, options->log);
  add_frame_selection_options(command, options->selection);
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
                      "Write one row per subgoal segment here ('-': stdout): segment, "
                      "start_frame, end_frame, start_time_s, end_time_s, budget, start_timecode, "
                      "end_timecode (times empty without frame times or fps)");
  command->add_option("--stats-csv", options->stats_csv_path,
                      "Write one row per frame here ('-': stdout): its segment and subgoal, the "
                      "raw and smoothed distance to it, whether it is a subgoal");
  command->add_option("--split-video", options->split_dir,
                      "Write one clip per segment into this folder (STEM-segment-000.mp4, ...)");
  command
      ->add_option("--save-images", options->save_images,
                   "Save N frames of each segment (3: first, middle, last) as JPEG")
      ->check(CLI::Range(1, 100));
  command->add_option("--images-dir", options->images_dir,
                      "Folder of --save-images (default: the --split-video folder)");
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
