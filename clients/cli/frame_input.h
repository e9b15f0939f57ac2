#pragma once
/// @file Options shared by the commands that read frames and run an encoder.

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/encode/encoder.h"
#include "daemon/encode/frame_source.h"
#include "daemon/encode/pipeline.h"

namespace uvd::cli {

/// Where frames come from: exactly one of video / frames.
struct FrameInputOptions {
  std::string video;                                           ///< --video FILE
  std::string frames;                                          ///< --frames DIR
  double fps = 0;                                              ///< --fps for --frames (0 = unknown)
  std::int64_t max_pixels = proto::DecodeLimits{}.max_pixels;  ///< --max-pixels
};

/// Registers --video, --frames, --fps and --max-pixels on `command`.
void add_frame_input_options(CLI::App* command, FrameInputOptions& options);

/// True if --video or --frames was given.
bool has_frame_input(const FrameInputOptions& options);

/// Opens the source; throws InputError naming the option and the reason.
std::unique_ptr<encode::FrameSource> open_frame_input(const FrameInputOptions& options);

/// The encoder choice: --encoder, --threads, --batch-size.
struct EncoderChoice {
  std::string spec = "pixel";      ///< --encoder
  encode::EncoderOptions options;  ///< --threads, --batch-size
};

/// Registers --encoder, --threads and --batch-size on `command`.
void add_encoder_options(CLI::App* command, EncoderChoice& choice);

/// Builds the encoder; throws InputError naming --encoder and the reason.
std::unique_ptr<encode::Encoder> open_encoder(const EncoderChoice& choice);

/// The encoder's identity as JSON: {"name", "dim", "fingerprint"}.
nlohmann::json encoder_json(const encode::Encoder& encoder);

/// Where save_embeddings() puts the encoder identity: PATH with ".npy" replaced by
/// ".encoder.json".
std::string embeddings_meta_path(const std::string& npy_path);

/// What save_embeddings() wrote beside a .npy; null / empty where the sidecar is absent.
struct EmbeddingsMeta {
  nlohmann::json encoder = nullptr;          ///< {"name", "dim", "fingerprint"} or null.
  nlohmann::json fps = nullptr;              ///< A number or null.
  std::vector<std::optional<double>> times;  ///< Per frame, seconds (null where unknown).
};

/// Reads the sidecar of `npy_path` if there is one; throws InputError naming `option` if it
/// is not valid JSON.
EmbeddingsMeta read_embeddings_meta(const std::string& option, const std::string& npy_path);

/// Writes L x D float32 embeddings to `path` and the encoder identity (plus fps and frame
/// times) next to it, so embeddings from different encoders are never mixed silently.
/// Throws InputError naming `option`.
void save_embeddings(const std::string& option, const std::string& path,
                     const encode::EncodedFrames& encoded, const encode::Encoder& encoder,
                     const encode::FrameSource& source);

/// Encodes every frame with a progress bar on stderr (when it is a terminal and not quiet);
/// maps bad frames to InputError naming the input option.
encode::EncodedFrames encode_input(const FrameInputOptions& input, encode::FrameSource& source,
                                   encode::Encoder& encoder, bool quiet, int thumbnail_side);

}  // namespace uvd::cli
