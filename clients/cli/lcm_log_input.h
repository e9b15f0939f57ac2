#pragma once
/// @file A demonstration read back from an lcm-logger file (`uvd decompose --lcm-log`): the
/// uvd.frame_t, uvd.frame_embedding_t or bot_core.image_t messages of one stream, as uvdd
/// received them.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"
#include "daemon/encode/frame_source.h"
#include "uvd/image_data_t.hpp"

namespace uvd::cli {

/// --lcm-log, --stream, --episode, --bot-core.
struct LcmLogOptions {
  std::string path;              ///< --lcm-log FILE
  std::string stream;            ///< --stream ID
  std::string episode;           ///< --episode ID ("" = the only one of the stream)
  std::string bot_core_channel;  ///< --bot-core CHANNEL: its bot_core.image_t are --stream's
};

/// Registers the options on `command`.
void add_lcm_log_options(CLI::App* command, LcmLogOptions& options);

/// The frames of one episode of one stream, in log order, as uvdd records a demo: a frame
/// whose frame_index is not after the previous one's is left out (uvdd refuses it).
struct LoggedEpisode {
  std::string episode;
  bool demo = true;                       ///< ROLE_DEMO frames (else ROLE_LIVE).
  std::vector<int> frame_indices;         ///< As sent (bot_core: counted from BEGIN_DEMO).
  std::vector<std::int64_t> utimes;       ///< Capture times as sent, microseconds.
  std::vector<uvd::image_data_t> images;  ///< frame_t / bot_core.image_t: the pixels.
  Embeddings embeddings;                  ///< frame_embedding_t: the values.
  std::string encoder;                    ///< frame_embedding_t: the sender's fingerprint.
  std::string encoder_name;               ///< frame_embedding_t: its name.
  std::string description;                ///< "FILE stream S episode E", for messages.

  /// True for frames to embed, false for embeddings the sender computed.
  bool has_images() const { return !images.empty(); }
  /// Seconds since the first frame (nullopt where the capture time is not after it).
  std::optional<double> time_s(std::size_t i) const;
};

/// Reads the episode. Throws InputError naming the option: the file is not an LCM log, the
/// stream has no frames in it (naming the streams it has), several episodes and no --episode
/// (naming them), frames and embeddings mixed in one episode (uvdd refuses that too), or
/// embeddings of different fingerprints or dims.
std::shared_ptr<const LoggedEpisode> read_lcm_log(const LcmLogOptions& options);

/// The episode's images as a frame source (Frame::index = frame_index as sent, time_s as
/// above), decoded as uvdd decodes them.
std::unique_ptr<encode::FrameSource> logged_frames(std::shared_ptr<const LoggedEpisode> episode,
                                                   const proto::DecodeLimits& limits);

}  // namespace uvd::cli
