/// @file Frame input and encoder options of the CLI.

#include "clients/cli/frame_input.h"

#include <fstream>

#include "clients/cli/commands.h"
#include "clients/term/progress_bar.h"
#include "daemon/io/npy.h"

namespace uvd::cli {

void add_frame_input_options(CLI::App* command, FrameInputOptions& options) {
  auto* video = command
                    ->add_option("--video", options.video,
                                 "Video file (anything OpenCV's FFmpeg backend reads)")
                    ->check(CLI::ExistingFile);
  auto* frames = command
                     ->add_option("--frames", options.frames,
                                  "Folder of .png/.jpg frames, read in natural order")
                     ->check(CLI::ExistingDirectory);
  video->excludes(frames);
  command
      ->add_option("--fps", options.fps,
                   "Frame rate of --frames, or of --embeddings / --lcm-log without one (times, "
                   "timecodes, clips)")
      ->check(CLI::PositiveNumber);
  command->add_option("--max-pixels", options.max_pixels, "Refuse frames larger than this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

bool has_frame_input(const FrameInputOptions& options) {
  return !options.video.empty() || !options.frames.empty();
}

std::unique_ptr<encode::FrameSource> open_frame_input(const FrameInputOptions& options) {
  proto::DecodeLimits limits;
  limits.max_pixels = options.max_pixels;
  try {
    if (!options.video.empty()) return encode::open_video(options.video, limits);
    std::optional<double> fps;
    if (options.fps > 0) fps = options.fps;
    return encode::open_frames_dir(options.frames, fps, limits);
  } catch (const proto::DecodeError& e) {
    throw InputError(std::string(options.video.empty() ? "--frames: " : "--video: ") + e.what());
  }
}

void add_encoder_options(CLI::App* command, EncoderChoice& choice) {
  command
      ->add_option("--encoder", choice.spec,
                   "pixel | kitchen | onnx:PATH | torchscript:PATH (sidecar PATH.json next to it)")
      ->capture_default_str();
  command->add_option("--threads", choice.options.threads, "Inference threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--batch-size", choice.options.batch_size, "Frames per forward pass")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
}

std::unique_ptr<encode::Encoder> open_encoder(const EncoderChoice& choice) {
  try {
    return encode::make_encoder(choice.spec, choice.options);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--encoder: ") + e.what());
  }
}

nlohmann::json encoder_json(const encode::Encoder& encoder) {
  return {{"name", encoder.name()}, {"dim", encoder.dim()}, {"fingerprint", encoder.fingerprint()}};
}

std::string embeddings_meta_path(const std::string& npy_path) {
  const std::string suffix = ".npy";
  const bool has_suffix =
      npy_path.size() > suffix.size() &&
      npy_path.compare(npy_path.size() - suffix.size(), suffix.size(), suffix) == 0;
  return (has_suffix ? npy_path.substr(0, npy_path.size() - suffix.size()) : npy_path) +
         ".encoder.json";
}

EmbeddingsMeta read_embeddings_meta(const std::string& option, const std::string& npy_path) {
  EmbeddingsMeta out;
  std::ifstream file(embeddings_meta_path(npy_path));
  if (!file) return out;
  try {
    const nlohmann::json meta = nlohmann::json::parse(file);
    out.encoder = meta.value("encoder", nlohmann::json(nullptr));
    out.fps = meta.value("fps", nlohmann::json(nullptr));
    for (const auto& t : meta.value("times_s", nlohmann::json::array()))
      out.times.push_back(t.is_number() ? std::optional<double>(t.get<double>()) : std::nullopt);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(option + ": bad " + embeddings_meta_path(npy_path) + ": " + e.what());
  }
  return out;
}

void save_embeddings(const std::string& option, const std::string& path,
                     const encode::EncodedFrames& encoded, const encode::Encoder& encoder,
                     const encode::FrameSource& source) {
  try {
    io::write_embeddings_npy(path, encoded.embeddings);
  } catch (const io::NpyError& e) {
    throw InputError(option + ": " + e.what());
  }
  nlohmann::json meta = {{"encoder", encoder_json(encoder)},
                         {"source", source.description()},
                         {"num_frames", encoded.embeddings.rows()}};
  meta["fps"] = source.fps() ? nlohmann::json(*source.fps()) : nlohmann::json(nullptr);
  nlohmann::json times = nlohmann::json::array();
  for (const auto& t : encoded.times) times.push_back(t ? nlohmann::json(*t) : nullptr);
  meta["times_s"] = times;
  const std::string meta_path = embeddings_meta_path(path);
  std::ofstream out(meta_path);
  if (!out) throw InputError(option + ": cannot write '" + meta_path + "'");
  out << meta.dump(2) << "\n";
}

encode::EncodedFrames encode_input(const FrameInputOptions& input, encode::FrameSource& source,
                                   encode::Encoder& encoder, bool quiet, int thumbnail_side) {
  term::ProgressBar bar("encode", !quiet && term::stderr_is_terminal());
  encode::PipelineOptions options;
  options.thumbnail_side = thumbnail_side;
  options.progress = [&bar](int done, std::optional<int> total) { bar.update(done, total); };
  try {
    encode::EncodedFrames encoded = encode::encode_source(source, encoder, options);
    bar.finish();
    return encoded;
  } catch (const proto::DecodeError& e) {
    bar.finish();
    throw InputError(std::string(input.video.empty() ? "--frames: " : "--video: ") + e.what());
  }
}

}  // namespace uvd::cli
