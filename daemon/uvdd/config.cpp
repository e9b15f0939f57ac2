/// @file The option table of uvdd and everything it drives.

#include "daemon/uvdd/config.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <ostream>
#include <stdexcept>

#include "daemon/core/goal_relay.h"
#include "daemon/options/decompose_options.h"
#include "daemon/options/help_markdown.h"
#include "daemon/options/option_table.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/lcm_url.h"
#include "proto_lcm/modes.h"
#include "proto_lcm/paging.h"
#include "proto_lcm/task_file.h"

namespace uvd::uvdd {
namespace {

// The least max-memory but 0 (a few demos of large embeddings).
constexpr std::int64_t kSmallestMaxMemory = std::int64_t{64} << 20;

// Where Config keeps the decomposition parameters: declared once for the table and
// decompose_params().
const options::DecomposeFields<Config> kDecomposeFields{&Config::min_interval, &Config::gamma,
                                                        &Config::window, &Config::normalize};

// A repeatable option of shell patterns over stream ids (none may be empty).
options::Option<Config> glob_list(const std::string& name, std::vector<std::string> Config::*field,
                                  std::string doc) {
  return options::list(
      name, field,
      [name](const std::string& v) {
        if (v.empty()) throw std::invalid_argument(name + ": a pattern is empty");
      },
      "GLOB", std::move(doc));
}

options::OptionTable<Config> build_table() {
  using C = Config;
  using options::choice;
  using options::list;
  using options::number;
  using options::text;
  return options::join_tables<Config>({
      {
          text("lcm-url", &C::lcm_url, proto::default_lcm_url(), "udpm:// or memq:// URL",
               "LCM provider URL (ttl=0 keeps traffic on this host)"),
          // file:// reads or writes a log file (mode=w overwrites it) and tcpq:// connects to a
          // server: never what a daemon means by accident.
          options::flag("any-lcm-provider", &C::any_lcm_provider, false,
                        "accept an lcm-url of any LCM provider (file://, tcpq://, mpudpm://), "
                        "not only udpm:// and memq://"),
          // LCM refuses channels over 63 characters: the prefix leaves room for the longest.
          text("prefix", &C::prefix, proto::kDefaultPrefix,
               fmt::format("printable ASCII, no spaces, at most {} characters",
                           proto::kMaxPrefixLength),
               "prefix of every channel name, so deployments can share a network",
               proto::kMaxPrefixLength),
          text("data-dir", &C::data_dir, proto::default_data_dir(), "path",
               "task library root; tasks live in DATA_DIR/tasks and survive restarts (default: "
               "$XDG_DATA_HOME/uvd, else ~/.local/share/uvd)"),
          // 20 demos at once took uvdd from 78 MB to 3.67 GB, then bad_alloc (issue 23,
          // finding 7): every per-stream limit held, nothing bounded their sum.
          number(
              "max-memory", &C::max_memory, std::int64_t{0}, std::int64_t{0}, std::int64_t{1} << 44,
              "bytes uvdd may hold for its senders: queued jobs and demos being recorded "
              "(counted 4 times: ending a demo copies it) and loaded tasks; past half of it a new "
              "demo is refused, past three quarters a demo frame is dropped (over_memory), "
              "live frames are always served (0 = half of the least of this machine's memory "
              "and the cgroup and rlimit limits; else at least 64 MiB)"),
          // Loaded tasks take about their file's size; their number was unbounded.
          number("max-task-memory", &C::max_task_memory, std::int64_t{1} << 30,
                 std::int64_t{1} << 20, std::int64_t{1} << 40,
                 "bytes of loaded tasks kept in memory, at most a quarter of max-memory; a task "
                 "is loaded when first needed (SET_TASK, GET_TASK), and beyond this the least "
                 "recently used ones no stream follows are unloaded, to be read from their files "
                 "again when next needed"),
          text("encoder", &C::encoder, "pixel", "pixel|kitchen|onnx:PATH|torchscript:PATH",
               "frozen visual encoder"),
          number("encoder-threads", &C::encoder_threads, 0, 0, 256,
                 "inference threads of the encoder (0 = one per core)"),
          number("workers", &C::workers, 2, 1, 64, "decode+encode worker threads"),
          number("live-queue", &C::live_queue, 2, 1, 1024,
                 "live frames waiting per stream; beyond it the oldest is dropped and counted"),
          number("demo-queue", &C::demo_queue, 4096, 1, 1000000,
                 "demo frames waiting per stream; beyond it frames are dropped and reported"),
          // Age from the kernel's receive timestamp (LCM's recv_utime), this host's clock:
          // robust to the sender's clock, and it counts the wait in the socket buffer while
          // uvdd was stopped, as well as the wait in uvdd's queue. Demo frames never.
          number("live-frame-deadline-ms", &C::live_frame_deadline_ms, 2000, 0, 3'600'000,
                 "live frames that arrived on this host more than this many milliseconds ago "
                 "(waiting in the socket buffer or uvdd's queue) are dropped and counted, not "
                 "answered late; demo frames never (0 = no deadline)"),
          // The count bounds alone let a stream queue 4096 frames of 4 MiB.
          number("stream-queue-bytes", &C::stream_queue_bytes, std::int64_t{128} << 20,
                 std::int64_t{1} << 20, std::int64_t{64} << 30,
                 "bytes of frames (image data, given embeddings) and commands waiting per "
                 "stream; beyond it a demo frame is dropped and reported (demo_overflow), a live "
                 "frame replaces the oldest waiting ones"),
          // Several daemons on one bus split the streams between them: by pattern, by shard,
          // or both. Streams outside a daemon's share are ignored without an error (another
          // daemon answers them), unlike allow-streams, which refuses them.
          glob_list("streams", &C::streams,
                    "serve only the stream ids matching one of these shell patterns and ignore the "
                    "others silently, leaving them to other daemons on the bus (repeatable; none: "
                    "every id)"),
          text("shard", &C::shard, "0/1", "I/N",
               "serve only the stream ids of shard I of N (FNV-1a hash of the id modulo N) and "
               "ignore the others silently; run one daemon per shard on one bus"),
          choice("answer-library", &C::answer_library, "auto", {"auto", "yes", "no"},
                 "answer the task library's commands (list, get, delete) and announce its "
                 "changes; auto: only shard 0, so that a fleet answers once"),
          glob_list("allow-streams", &C::allow_streams,
                    "accept only stream ids matching one of these shell patterns, e.g. 'arm?-*', "
                    "and refuse the others with stream_not_allowed (repeatable; none: every id)"),
          number("max-stream-rate", &C::max_stream_rate, 240.0, 1.0, 1e6,
                 "messages per second one stream may send (1 s burst); the rest are dropped "
                 "with rate_limited"),
          number("max-frame-bytes", &C::max_frame_bytes,
                 static_cast<std::int64_t>(proto::kMaxMessageBytes), 1024, 256 << 20,
                 "largest image data of one frame; larger ones get too_large (LCM loses "
                 "messages over the receivers' recv_buf_size)"),
          // LCM sends a message of up to 65,499 bytes (less the channel name) as one datagram:
          // pages of this size are each delivered or lost whole, and a client joins a final list
          // from the pages of repeated sends (it re-asks under loss).
          number("max-output-bytes", &C::max_output_bytes, 60000,
                 static_cast<std::int64_t>(proto::kMinPageBytes),
                 static_cast<std::int64_t>(proto::kMaxMessageBytes),
                 "largest subgoal or task list message published; longer lists are sent as "
                 "pages (the client library joins them)"),
          number("shutdown-timeout", &C::shutdown_timeout, 3.0, 0.0, 3600.0,
                 "seconds SIGTERM/SIGINT go on with the queued frames and commands; what is still "
                 "queued then is discarded (its demos reported, not stored), so a stop is "
                 "prompt whatever is queued"),
          // LCM names no sender: a requester is the request's stream field (empty for the
          // client library's requests), so the total rate is what holds a flood of names.
          number("library-request-rate", &C::library_request_rate, 5.0, 0.1, 1e6,
                 "LIST_TASKS, GET_TASK and DELETE_TASK requests per second of one requester "
                 "(the request's stream field; 2 s burst); the rest get rate_limited"),
          number("library-total-rate", &C::library_total_rate, 20.0, 0.1, 1e6,
                 "LIST_TASKS, GET_TASK and DELETE_TASK requests per second of all requesters "
                 "together (2 s burst); the rest get rate_limited"),
          number("library-output-rate", &C::library_output_rate, 8e6, 1e4, 1e10,
                 "bytes per second of the answers to LIST_TASKS and GET_TASK, sent page by page "
                 "off the bus thread (1 s burst); requests beyond 8 waiting get rate_limited"),
          number("max-streams", &C::max_streams, 256, 1, 100000,
                 "active streams tracked at once (idle ones are evicted, see "
                 "stream-idle-timeout)"),
          number("stream-idle-timeout", &C::stream_idle_timeout, 600.0, 1.0, 1e7,
                 "seconds without input after which a stream is forgotten (its task too)"),
          number("unbound-stream-idle-timeout", &C::unbound_stream_idle_timeout, 10.0, 0.1, 1e7,
                 "seconds without input after which a stream that never followed a task or "
                 "began a demo is forgotten; when max-streams are active, such a stream (the "
                 "longest idle) makes room for a new one at once"),
          number("max-demo-frames", &C::max_demo_frames, 18000, 1, 10'000'000,
                 "longest demo recorded, frames (18000 = 10 min at 30 Hz); later frames are "
                 "refused"),
          number("max-missing-fraction", &C::max_missing_fraction, 0.25, 0.0, 1.0,
                 "a finished demo missing a larger share of its frames is not stored"),
          number("demo-idle-timeout", &C::demo_idle_timeout, 30.0, 0.1, 1e7,
                 "seconds without input after which an open demo is closed as if END_DEMO came"),
          number("error-burst", &C::error_burst, 5, 1, 1'000'000,
                 "errors of one code on one stream published back to back before rate limiting"),
          number("error-rate", &C::error_rate, 1.0, 0.0, 1e6,
                 "errors per second of one code on one stream beyond the burst (the rest are "
                 "counted as suppressed)"),
          number("error-total-burst", &C::error_total_burst, 200, 1, 1'000'000,
                 "errors of all streams and codes together published back to back before the "
                 "total rate applies"),
          number("error-total-rate", &C::error_total_rate, 50.0, 0.0, 1e6,
                 "errors per second of all streams and codes together beyond that burst (a "
                 "flood with a new stream id per message is held to it; the rest are counted "
                 "as suppressed)"),
          // Short: a sender learns from no_task that its SET_TASK was lost (uvd stream sends it
          // again), so a second loss in a row costs at most this long.
          number("no-task-reminder", &C::no_task_reminder, 1.0, 0.1, 1e6,
                 "a live stream that follows no task gets one no_task error, then one reminder "
                 "per this many seconds (not one per frame)"),
          // Decoding costs about the same per pixel whatever the file size, so this bounds
          // what one small hostile JPEG can cost. 2560 x 1600: 1080p, 1440p and ZED 2K
          // cameras fit; give 4K cameras their own cap with stream-max-pixels.
          number("max-pixels", &C::max_pixels, 4'096'000, 1, kMaxPixelsBound,
                 "largest accepted image, width * height (checked in the header before "
                 "decoding)"),
          list(
              "stream-max-pixels", &C::stream_max_pixels,
              [](const std::string& v) { parse_stream_pixel_cap(v); }, "STREAM=PIXELS",
              "largest accepted image of one stream, overriding max-pixels (repeatable)"),
          number("provisional-interval", &C::provisional_interval, 1.0, 0.0, 3600.0,
                 "seconds between provisional subgoal lists during a demo (0 = off)"),
          number("thumbnail-size", &C::thumbnail_size, 96, 8, 1024,
                 "longer side of subgoal thumbnails, pixels"),
      },
      options::decompose_options(kDecomposeFields),
      {
          choice("goal-mode", &C::goal_mode, "budgeted", proto::goal_mode_names(),
                 "default goal mode of live streams"),
          choice("reward-mode", &C::reward_mode, "uvd", proto::reward_mode_names(),
                 "default reward of live streams"),
          // The relay's defaults are the core's, as for the in-process evaluator (uvd-policy).
          number("epsilon", &C::epsilon, RelayParams{}.epsilon, 1e-9, 10.0,
                 "relay and reward: normalised distance under which a goal is reached"),
          number("delta", &C::delta, RelayParams{}.delta, 0, 1000000,
                 "relay: budget tolerance, steps"),
          number("alpha", &C::alpha, 5.0, -1e6, 1e6, "reward: weight of the progress term"),
          number("beta", &C::beta, 3.0, -1e6, 1e6,
                 "reward: bonus for reaching the current subgoal"),
          number("gamma-r", &C::gamma_r, 6.0, -1e6, 1e6,
                 "reward: bonus for reaching the final subgoal"),
          list(
              "bot-core", &C::bot_core, [](const std::string& v) { parse_bot_core_mapping(v); },
              "CHANNEL=STREAM",
              "bot_core.image_t channel served as a live stream, CHANNEL=STREAM (repeatable)"),
          choice("log-level", &C::log_level, "info",
                 {"trace", "debug", "info", "warn", "error", "critical", "off"}, "spdlog level"),
      },
  });
}

}  // namespace

const options::OptionTable<Config>& option_table() {
  static const options::OptionTable<Config> table = build_table();
  return table;
}

DecomposeParams decompose_params(const Config& config) {
  return options::decompose_params(config, kDecomposeFields);
}

Config default_config() { return options::default_config(option_table()); }

BotCoreMapping parse_bot_core_mapping(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("bot-core: '{}' is not CHANNEL=STREAM", text));
  BotCoreMapping mapping{text.substr(0, eq), text.substr(eq + 1)};
  if (mapping.channel.size() > proto::kMaxChannelLength)
    throw std::invalid_argument(
        fmt::format("bot-core: channel of {} characters, over the {} LCM allows",
                    mapping.channel.size(), proto::kMaxChannelLength));
  if (auto problem = proto::stream_id_problem(mapping.stream))
    throw std::invalid_argument(fmt::format("bot-core: stream of '{}' {}", text, *problem));
  return mapping;
}

StreamPixelCap parse_stream_pixel_cap(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("stream-max-pixels: '{}' is not STREAM=PIXELS", text));
  StreamPixelCap cap{text.substr(0, eq), 0};
  if (auto problem = proto::stream_id_problem(cap.stream))
    throw std::invalid_argument(
        fmt::format("stream-max-pixels: stream of '{}' {}", text, *problem));
  const std::string value = text.substr(eq + 1);
  std::size_t used = 0;
  try {
    cap.max_pixels = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty() || cap.max_pixels < 1 ||
      cap.max_pixels > kMaxPixelsBound)
    throw std::invalid_argument(fmt::format(
        "stream-max-pixels: '{}' is not a pixel count in [1, {}]", value, kMaxPixelsBound));
  return cap;
}

proto::Shard shard(const Config& config) { return proto::parse_shard(config.shard); }

bool answers_library(const Config& config) {
  return config.answer_library == "yes" ||
         (config.answer_library == "auto" && shard(config).index == 0);
}

void validate(const Config& config) {
  if (config.lcm_url.empty()) throw std::invalid_argument("lcm-url: is empty");
  if (!config.any_lcm_provider) {
    const auto provider_end = config.lcm_url.find("://");
    const std::string provider = provider_end == std::string::npos || provider_end > 16
                                     ? std::string()
                                     : config.lcm_url.substr(0, provider_end + 3);
    if (provider != "udpm://" && provider != "memq://")
      throw std::invalid_argument(fmt::format(
          "lcm-url: provider '{}' is refused: uvdd serves on udpm:// (memq:// in tests); give "
          "--any-lcm-provider for another (file:// writes or replays a log file)",
          provider.empty() ? "(none)" : proto::escape_unprintable(provider)));
  }
  try {
    shard(config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("shard: ") + e.what());
  }
  if (config.data_dir.empty()) throw std::invalid_argument("data-dir: is empty");
  if (config.max_memory != 0 && config.max_memory < kSmallestMaxMemory)
    throw std::invalid_argument(fmt::format(
        "max-memory: {} bytes is less than {} (64 MiB), too little for one demo of large "
        "embeddings; 0 takes half of this machine's memory",
        config.max_memory, kSmallestMaxMemory));
  if (config.encoder.empty()) throw std::invalid_argument("encoder: is empty");
  if (config.stream_queue_bytes < config.max_frame_bytes)
    throw std::invalid_argument(fmt::format(
        "stream-queue-bytes: {} is less than max-frame-bytes = {}: a frame of that size could "
        "never be queued",
        config.stream_queue_bytes, config.max_frame_bytes));
  if (config.unbound_stream_idle_timeout > config.stream_idle_timeout)
    throw std::invalid_argument(
        "unbound-stream-idle-timeout: must not be longer than stream-idle-timeout");
  if (config.stream_idle_timeout <= config.demo_idle_timeout)
    throw std::invalid_argument(
        "stream-idle-timeout: must be longer than demo-idle-timeout (an idle demo is closed "
        "before its stream is forgotten)");
  for (const char c : config.prefix) {
    if (c <= ' ' || c > '~')
      throw std::invalid_argument("prefix: only printable ASCII without spaces is allowed");
  }
  std::vector<std::string> channels;
  for (const auto& entry : config.bot_core) {
    const BotCoreMapping mapping = parse_bot_core_mapping(entry);
    for (const auto& seen : channels) {
      if (seen == mapping.channel)
        throw std::invalid_argument(
            fmt::format("bot-core: channel '{}' is mapped twice", mapping.channel));
    }
    if (mapping.channel.rfind(config.prefix, 0) == 0 && !config.prefix.empty())
      throw std::invalid_argument(fmt::format(
          "bot-core: channel '{}' starts with the prefix '{}' used by uvdd's own channels",
          mapping.channel, config.prefix));
    channels.push_back(mapping.channel);
  }
}

std::string format_config(const Config& config) {
  return options::format_config("uvdd", option_table(), config);
}

ParseOutcome parse_command_line(int argc, const char* const* argv, std::ostream& out,
                                std::ostream& err) {
  Config config = default_config();
  CLI::App app{"uvdd: the Universal Visual Decomposer daemon on the LCM bus", "uvdd"};
  options::add_options(app, config, option_table());
  options::add_config_file_options(app);
  options::add_help_markdown(app, "uvdd", out);
  try {
    app.parse(argc, argv);
    options::apply_config_file(app);
    validate(config);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return {std::nullopt, 0};
  } catch (const CLI::Success&) {  // --help-markdown printed the options
    return {std::nullopt, 0};
  } catch (const CLI::ParseError& e) {
    err << "uvdd: error: " << e.what() << "\n";
    return {std::nullopt, 2};
  } catch (const std::invalid_argument& e) {
    err << "uvdd: error: " << e.what() << "\n";
    return {std::nullopt, 2};
  }
  if (options::print_config_requested(app)) {
    out << format_config(config);
    return {std::nullopt, 0};
  }
  return {config, 0};
}

}  // namespace uvd::uvdd
