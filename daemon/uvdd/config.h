#pragma once
/// @file uvdd's configuration: one table (name, default, bounds, doc; daemon/options) drives the
/// config file, the command-line flags, --help, validation and --print-config.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "proto_lcm/shard.h"

namespace uvd::options {
template <typename Config>
struct Option;  // daemon/options/option.h
}

namespace uvd::uvdd {

/// The effective configuration of the daemon. Defaults, bounds and docs live in option_table().
struct Config {
  std::string lcm_url;                  ///< LCM provider URL.
  bool any_lcm_provider = false;        ///< Accept an lcm_url of any provider, not only udpm/memq.
  std::string prefix;                   ///< Prefix of every channel name.
  std::string data_dir;                 ///< Task library root.
  std::int64_t max_memory = 0;          ///< Budget of queues, open demos, loaded tasks (0: auto).
  std::int64_t max_task_memory = 0;     ///< Bytes of loaded tasks kept (LRU unloaded beyond).
  std::string encoder;                  ///< Encoder spec: pixel | onnx:PATH | torchscript:PATH.
  int encoder_threads = 0;              ///< Inference threads of the encoder (0 = one per core).
  int workers = 0;                      ///< Decode+encode worker threads.
  int live_queue = 0;                   ///< Live frames waiting per stream (newest wins beyond).
  int demo_queue = 0;                   ///< Demo frames waiting per stream (overflow is reported).
  int live_frame_deadline_ms = 0;       ///< Live frames older than this are dropped (0 = never).
  std::int64_t stream_queue_bytes = 0;  ///< Bytes of jobs waiting per stream.
  double shutdown_timeout = 0;          ///< Seconds a stop drains the queues before discarding.
  std::vector<std::string> streams;     ///< This daemon's stream id patterns (empty: all).
  std::string shard;                    ///< This daemon's shard of the stream ids, "I/N".
  std::string answer_library;           ///< Answer task library commands: auto | yes | no.
  std::vector<std::string> allow_streams;  ///< Stream id patterns accepted (empty: every id).
  double max_stream_rate = 0;              ///< Messages per second one stream may send.
  std::int64_t max_frame_bytes = 0;        ///< Largest accepted image data of one frame.
  std::int64_t max_output_bytes = 0;       ///< Largest subgoal or task list page published.
  double library_request_rate = 0;         ///< LIST/GET/DELETE_TASK per second per requester.
  double library_total_rate = 0;           ///< LIST/GET/DELETE_TASK per second of all requesters.
  double library_output_rate = 0;          ///< Bytes per second of LIST_TASKS/GET_TASK answers.
  int max_streams = 0;                     ///< Active streams tracked at once.
  double stream_idle_timeout = 0;  ///< Seconds without input after which a stream is evicted.
  /// The same for a stream that never followed a task or began a demo (evicted first when the
  /// streams are full).
  double unbound_stream_idle_timeout = 0;
  int max_demo_frames = 0;          ///< Longest demo recorded, frames (indices 0 .. n - 1).
  double max_missing_fraction = 0;  ///< Above it a finished demo is refused.
  double demo_idle_timeout = 0;     ///< Seconds without input after which a demo is closed.
  int error_burst = 0;              ///< Errors per stream and code published back to back.
  double error_rate = 0;            ///< Errors per second per stream and code beyond the burst.
  int error_total_burst = 0;        ///< Errors of all streams and codes back to back.
  double error_total_rate = 0;      ///< Errors per second of all streams and codes beyond it.
  double no_task_reminder = 0;      ///< Seconds between no_task reminders of one stream.
  std::int64_t max_pixels = 0;      ///< Largest accepted image, width * height.
  std::vector<std::string> stream_max_pixels;  ///< Per-stream caps, STREAM=PIXELS each.
  double provisional_interval = 0;    ///< Seconds between provisional subgoal lists (0 = off).
  int thumbnail_size = 0;             ///< Longer side of subgoal thumbnails, pixels.
  int min_interval = 0;               ///< Decomposition: minimal frames between subgoals (m).
  double gamma = 0;                   ///< Decomposition: RBF bandwidth, 1/frame^2.
  int window = 0;                     ///< Decomposition: look-back window W (0 = none).
  bool normalize = false;             ///< Decomposition: normalise each distance curve.
  std::string goal_mode;              ///< Default goal mode: budgeted | distance | nearest.
  std::string reward_mode;            ///< Default reward: uvd | final-goal.
  double epsilon = 0;                 ///< Relay/reward: reached-threshold on dn.
  int delta = 0;                      ///< Relay: budget tolerance, steps.
  double alpha = 0;                   ///< Reward: progress weight.
  double beta = 0;                    ///< Reward: subgoal bonus.
  double gamma_r = 0;                 ///< Reward: final-goal bonus.
  std::vector<std::string> bot_core;  ///< bot_core.image_t channels, CHANNEL=STREAM each.
  std::string log_level;              ///< spdlog level.
};

/// Every option of uvdd, in --help order.
const std::vector<options::Option<Config>>& option_table();

/// A Config with every option at its default.
Config default_config();

/// The core's decomposition parameters of `config` (window 0 = none).
DecomposeParams decompose_params(const Config& config);

/// The shard of a validated config.
proto::Shard shard(const Config& config);

/// True if the daemon of a validated config answers the task library's commands: answer-library
/// yes, or auto and shard index 0 (one daemon of a sharded fleet answers them).
bool answers_library(const Config& config);

/// Checks what per-option bounds cannot: throws std::invalid_argument naming the option.
void validate(const Config& config);

/// The effective configuration as a TOML file that --config reads back, with docs.
std::string format_config(const Config& config);

/// What parse_command_line() decided.
struct ParseOutcome {
  std::optional<Config> config;  ///< Set when the daemon should run.
  int exit_code = 0;             ///< Exit code otherwise (0 for --help/--print-config, 2 bad).
};

/// Parses flags and the optional config file (flags win); handles --help and --print-config
/// (written to `out`) and reports bad options on `err`.
ParseOutcome parse_command_line(int argc, const char* const* argv, std::ostream& out,
                                std::ostream& err);

/// A parsed "CHANNEL=STREAM" mapping of --bot-core.
struct BotCoreMapping {
  std::string channel;  ///< LCM channel carrying bot_core.image_t.
  std::string stream;   ///< Stream id its frames get.
};

/// Parses one --bot-core entry; throws std::invalid_argument naming the reason.
BotCoreMapping parse_bot_core_mapping(const std::string& text);

/// The largest max-pixels and stream-max-pixels (OpenCV's own decoding cap is 2^30).
inline constexpr std::int64_t kMaxPixelsBound = 1'000'000'000;

/// A parsed "STREAM=PIXELS" entry of --stream-max-pixels.
struct StreamPixelCap {
  std::string stream;         ///< Stream id.
  std::int64_t max_pixels{};  ///< Its largest accepted image, width * height.
};

/// Parses one --stream-max-pixels entry; throws std::invalid_argument naming the reason.
StreamPixelCap parse_stream_pixel_cap(const std::string& text);

}  // namespace uvd::uvdd
