/// @file Daemon: intake on the bus thread, workers, heartbeat.

#include "daemon/uvdd/daemon.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fnmatch.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "daemon/uvdd/host_name.h"
#include "daemon/uvdd/subgoal_list.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/modes.h"

namespace uvd::uvdd {
namespace {

using bus::steady_ns;

// Messages LCM may hold for the bus thread before it drops newer ones.
constexpr int kFrameChannelQueue = 10000;
constexpr int kControlChannelQueue = 1000;
constexpr int kBotCoreChannelQueue = 100;
// Largest embedding a sender may send (frame_embedding_t.dim): beyond any encoder in use.
constexpr int kMaxEmbeddingDim = 65536;
// Largest |value| of an embedding a sender may send. A difference of two such embeddings has
// components of at most 2e16, squares of at most 4e32, and its squared norm over 65536
// dimensions is at most 2.6e37: below FLT_MAX (3.4e38) with a margin of 13 for rounding, so
// every squared distance stays finite in float. Before, 3e38 was taken (issue 23, finding 14).
constexpr float kMaxEmbeddingValue = 1e16F;

using Problem = std::optional<std::pair<ErrorCode, std::string>>;

// How long a message waited between its arrival on this host and its intake now: LCM's receive
// time is the kernel's timestamp of the datagram (SO_TIMESTAMP), so this is its wait in the
// socket buffer, e.g. while uvdd was stopped (SIGSTOP). Both times are this host's clock: the
// sender's clock is never compared with it.
std::int64_t arrival_wait_ns(const bus::Received& where) {
  return std::max<std::int64_t>(0, bus::now_utime() - where.recv_utime) * 1000;
}

OutputLimits output_limits(const Config& config) {
  OutputLimits limits;
  limits.errors = {config.error_burst, config.error_rate};
  limits.errors_total = ErrorRateLimit{config.error_total_burst, config.error_total_rate};
  // A live stream without a task: told once, then reminded (not once per frame).
  limits.errors_per_code[ErrorCode::kNoTask] = {1, 1.0 / config.no_task_reminder};
  limits.max_page_bytes = static_cast<std::size_t>(config.max_output_bytes);
  return limits;
}

// Why a frame's role or index is refused, if it is.
Problem frame_problem(std::int8_t role, int frame_index) {
  if (role != uvd::frame_t::ROLE_DEMO && role != uvd::frame_t::ROLE_LIVE &&
      role != uvd::frame_t::ROLE_EMBED_ONLY)
    return std::pair(ErrorCode::kBadField,
                     fmt::format("role: unknown value {}; expected 1 (demo), 2 (live) or 3 "
                                 "(embed-only)",
                                 int{role}));
  if (frame_index < 0)
    return std::pair(ErrorCode::kBadField, fmt::format("frame_index: {} is negative", frame_index));
  return std::nullopt;
}

// Why the episode id of a frame or command is refused, if it is: the rules of task ids (a demo's
// episode becomes one: 1-128 characters of [A-Za-z0-9._-], not starting with '.'); empty is
// allowed (live frames need none; BEGIN_DEMO refuses it itself). Before, any bytes were taken:
// 3 MB ids went into every heartbeat, "x\n<line>" forged a log line.
Problem episode_problem(const std::string& episode) {
  if (episode.empty()) return std::nullopt;
  if (auto problem = proto::task_id_problem(episode))
    return std::pair(ErrorCode::kBadTaskId, "episode: " + *problem);
  return std::nullopt;
}

// Why an embedding a sender computed is refused, if it is.
Problem embedding_problem(const uvd::frame_embedding_t& in) {
  const auto bad = [](std::string text) {
    return std::pair(ErrorCode::kBadField, std::move(text));
  };
  if (auto problem = proto::encoder_fingerprint_problem(in.encoder))
    return bad("encoder: " + *problem);
  if (auto problem = proto::printable_text_problem(in.encoder_name, proto::kMaxEncoderNameLength))
    return bad("encoder_name: " + *problem);
  if (in.dim < 1 || in.dim > kMaxEmbeddingDim)
    return bad(fmt::format("dim: {} is not in 1 .. {}", in.dim, kMaxEmbeddingDim));
  for (std::size_t k = 0; k < in.values.size(); ++k) {
    if (!std::isfinite(in.values[k]))
      return std::pair(ErrorCode::kBadEmbedding,
                       fmt::format("values[{}]: {} is not finite", k, in.values[k]));
    if (std::fabs(in.values[k]) > kMaxEmbeddingValue)
      return std::pair(ErrorCode::kBadEmbedding,
                       fmt::format("values[{}]: {} is too large: |value| must be at most {} for "
                                   "squared distances to stay finite",
                                   k, in.values[k], kMaxEmbeddingValue));
  }
  return std::nullopt;
}

// Any of the shell patterns matches `stream` (no patterns: none does).
bool matches_any(const std::vector<std::string>& globs, const std::string& stream) {
  return std::any_of(globs.begin(), globs.end(), [&](const std::string& glob) {
    return ::fnmatch(glob.c_str(), stream.c_str(), 0) == 0;
  });
}

Services make_services(const Config& c, encode::Encoder& encoder, TaskStore& tasks,
                       Outputs& outputs, ActiveDemos& demos, const MemoryBudget& memory) {
  proto::DecodeLimits limits;
  limits.max_pixels = c.max_pixels;
  const DecomposeParams decompose = decompose_params(c);
  validate(decompose);
  RelayParams relay;
  relay.epsilon = c.epsilon;
  relay.delta = c.delta;
  RewardParams reward;
  reward.alpha = c.alpha;
  reward.beta = c.beta;
  reward.gamma = c.gamma_r;
  reward.epsilon = c.epsilon;
  std::map<std::string, std::int64_t> stream_max_pixels;
  for (const auto& entry : c.stream_max_pixels) {
    const StreamPixelCap cap = parse_stream_pixel_cap(entry);
    stream_max_pixels[cap.stream] = cap.max_pixels;
  }
  return Services{encoder,
                  limits,
                  std::move(stream_max_pixels),
                  tasks,
                  outputs,
                  demos,
                  memory,
                  decompose,
                  relay,
                  reward,
                  proto::goal_mode_from_name(c.goal_mode),
                  proto::reward_mode_from_name(c.reward_mode),
                  c.provisional_interval,
                  c.thumbnail_size,
                  c.max_demo_frames,
                  c.max_missing_fraction,
                  c.demo_idle_timeout,
                  std::int64_t{c.live_frame_deadline_ms} * 1'000'000,
                  answers_library(c)};
}

}  // namespace

Daemon::Daemon(const Config& config, bus::Bus& bus, encode::Encoder& encoder, TaskStore& tasks)
    : config_(config),
      shard_(shard(config)),
      answers_library_(answers_library(config)),
      daemon_id_(fmt::format("{}:{}", host_name(), ::getpid())),
      bus_(bus),
      encoder_(encoder),
      tasks_(tasks),
      outputs_(bus, proto::Channels(config.prefix), output_limits(config)),
      library_(tasks, outputs_,
               LibraryLimits{config.library_request_rate, config.library_total_rate,
                             config.library_output_rate,
                             static_cast<std::size_t>(config.max_output_bytes)},
               answers_library(config)),
      memory_(effective_max_memory(config.max_memory),
              [this] {
                return MemoryUse{queue_.bytes(), demos_.bytes(),
                                 static_cast<std::int64_t>(tasks_.loaded_bytes())};
              }),
      services_(make_services(config_, encoder, tasks, outputs_, demos_, memory_)),
      queue_(config.live_queue, config.demo_queue, config.workers, {}, config.stream_queue_bytes),
      started_(std::chrono::steady_clock::now()),
      last_status_(started_) {
  const proto::Channels& ch = outputs_.channels();
  // The bus checks input bytes before decoding (proto_lcm/wire_check.h): decode() allocates
  // what length fields declare.
  subscriptions_.push_back(bus_.subscribe(ch.frame, &Daemon::on_frame, this, kFrameChannelQueue));
  subscriptions_.push_back(
      bus_.subscribe(ch.frame_embedding, &Daemon::on_frame_embedding, this, kFrameChannelQueue));
  subscriptions_.push_back(
      bus_.subscribe(ch.control, &Daemon::on_control, this, kControlChannelQueue));
  for (const auto& entry : config_.bot_core) {
    const BotCoreMapping mapping = parse_bot_core_mapping(entry);
    if (!serves(mapping.stream)) {  // one fleet config for every daemon: another serves it
      spdlog::info("not serving bot_core.image_t on {}: stream '{}' is another daemon's",
                   mapping.channel, mapping.stream);
      continue;
    }
    subscriptions_.push_back(bus_.subscribe<bot_core::image_t>(
        mapping.channel,
        [this, stream = mapping.stream](const bot_core::image_t& image, const bus::Received& w) {
          on_bot_core(stream, image, w);
        },
        kBotCoreChannelQueue));
    spdlog::info("serving bot_core.image_t on {} as stream '{}'", mapping.channel, mapping.stream);
  }
  // After the last check of the config, so that a refused config leaves no handler behind.
  bus_.set_fault_handler(
      [this](const bus::Received& w, const std::string& what) { on_fault(w, what); });
  for (int i = 0; i < config_.workers; ++i) workers_.emplace_back([this] { worker_loop(); });
  spdlog::info("uvdd: encoder {} (fingerprint {}, dim {}), {} workers, {} tasks, channels {}*",
               encoder_.name(), encoder_.fingerprint(), encoder_.dim(), config_.workers,
               tasks_.size(), config_.prefix);
  spdlog::info(
      "uvdd: max-memory {} MiB{}: new demos refused past {:.0f}% of it, demo frames past {:.0f}% "
      "(open demos counted {} times)",
      memory_.max_bytes() >> 20,
      config_.max_memory > 0 ? "" : " (half of this machine's least memory limit)",
      100 * MemoryBudget::kNewDemoShare, 100 * MemoryBudget::kDemoFrameShare,
      MemoryBudget::kDemoCopies);
  if (shard_.count > 1 || !config_.streams.empty())
    spdlog::info("uvdd {}: serving shard {} of the stream ids{}{}", daemon_id_,
                 proto::format_shard(shard_), config_.streams.empty() ? "" : " matching ",
                 fmt::join(config_.streams, " "));
  if (answers_library_)
    publish_tasks();  // tasks other daemons store or delete: Library refreshes every second
  else
    spdlog::info("uvdd: leaving the task library's commands to another daemon (answer-library)");
}

Daemon::~Daemon() {
  shutdown();
  bus_.set_fault_handler({});  // the bus may outlive this daemon
}

void Daemon::worker_loop() {
  Lane* lane = nullptr;
  Job job;
  while (queue_.take(lane, job)) {
    lane->processor->run(job);
    queue_.finished(*lane);
  }
}

void Daemon::on_fault(const bus::Received& where, const std::string& what) {
  // Whose stream it was cannot be read from bytes that do not decode: one daemon reports it.
  if (answers_library_)
    outputs_.error({"", "", -1, where.channel}, ErrorCode::kMalformedMessage, what);
}

bool Daemon::serves(const std::string& stream) const {
  return proto::serves(shard_, stream) &&
         (config_.streams.empty() || matches_any(config_.streams, stream));
}

bool Daemon::allowed(const std::string& stream) const {
  return config_.allow_streams.empty() || matches_any(config_.allow_streams, stream);
}

StreamProcessor* Daemon::processor_for(const std::string& stream, const ErrorContext& where) {
  StreamProcessor* processor = stream_for(stream, where);
  return processor != nullptr && admit(*processor, where) ? processor : nullptr;
}

StreamProcessor* Daemon::stream_for(const std::string& stream, const ErrorContext& where) {
  if (!serves(stream)) return nullptr;  // another daemon's: it answers, this one stays silent
  if (auto problem = proto::stream_id_problem(stream)) {
    outputs_.error(where, ErrorCode::kBadStream, "stream: " + *problem);
    return nullptr;
  }
  if (!allowed(stream)) {
    outputs_.error(where, ErrorCode::kStreamNotAllowed,
                   fmt::format("stream: '{}' matches no allow-streams pattern", stream));
    return nullptr;
  }
  auto it = streams_.find(stream);
  if (it == streams_.end()) {
    if (static_cast<int>(streams_.size()) >= config_.max_streams && !make_room(steady_ns())) {
      outputs_.error(where, ErrorCode::kTooManyStreams,
                     fmt::format("stream: '{}' would exceed max-streams = {} active streams, "
                                 "each following a task or recording a demo (a stream is "
                                 "forgotten after {} s without input)",
                                 stream, config_.max_streams, config_.stream_idle_timeout));
      return nullptr;
    }
    it = streams_.emplace(stream, std::make_unique<StreamProcessor>(stream, services_)).first;
    spdlog::info("new stream '{}'", stream);
  }
  return it->second.get();
}

bool Daemon::admit(StreamProcessor& processor, const ErrorContext& where) {
  if (processor.admit(steady_ns(), config_.max_stream_rate)) return true;
  processor.count_rejected();
  outputs_.error(where, ErrorCode::kRateLimited,
                 fmt::format("stream: more than max-stream-rate = {} messages per second; "
                             "this one was dropped",
                             config_.max_stream_rate));
  return false;
}

bool Daemon::dropped_late(StreamProcessor& processor, std::int8_t role, std::int64_t waited_ns) {
  if (role != uvd::frame_t::ROLE_LIVE || !processor.past_deadline(waited_ns)) return false;
  processor.note_input(steady_ns());
  processor.count_received();
  processor.count_late_live(waited_ns);
  return true;
}

void Daemon::on_frame(const uvd::frame_t& frame, const bus::Received& where) {
  const ErrorContext context{frame.stream, frame.episode, frame.frame_index, where.channel};
  StreamProcessor* processor = stream_for(frame.stream, context);
  if (processor == nullptr) return;
  const std::int64_t waited_ns = arrival_wait_ns(where);
  if (dropped_late(*processor, frame.role, waited_ns) || !admit(*processor, context)) return;
  processor->count_received();
  auto problem = frame_problem(frame.role, frame.frame_index);
  if (!problem) problem = episode_problem(frame.episode);
  if (problem) {
    processor->count_rejected();
    outputs_.error(context, problem->first, problem->second);
    return;
  }
  if (frame.image.size > config_.max_frame_bytes) {
    processor->count_rejected();
    if (frame.role == uvd::frame_t::ROLE_DEMO)
      processor->count_dropped_demo(frame.episode, frame.frame_index);
    outputs_.error(context, ErrorCode::kTooLarge,
                   fmt::format("image.size: {} bytes is over max-frame-bytes = {}",
                               frame.image.size, config_.max_frame_bytes));
    return;
  }
  enqueue_frame(*processor, frame, where, waited_ns);
}

void Daemon::on_frame_embedding(const uvd::frame_embedding_t& in, const bus::Received& where) {
  const ErrorContext context{in.stream, in.episode, in.frame_index, where.channel};
  StreamProcessor* processor = stream_for(in.stream, context);
  if (processor == nullptr) return;
  const std::int64_t waited_ns = arrival_wait_ns(where);
  if (dropped_late(*processor, in.role, waited_ns) || !admit(*processor, context)) return;
  processor->count_received();
  auto problem = frame_problem(in.role, in.frame_index);
  if (!problem) problem = episode_problem(in.episode);
  if (!problem) problem = embedding_problem(in);
  if (problem) {
    processor->count_rejected();
    if (in.role == uvd::frame_t::ROLE_DEMO && in.frame_index >= 0)
      processor->count_dropped_demo(in.episode, in.frame_index);
    outputs_.error(context, problem->first, problem->second);
    return;
  }
  uvd::frame_t frame{};
  frame.utime = in.utime;
  frame.stream = in.stream;
  frame.episode = in.episode;
  frame.frame_index = in.frame_index;
  frame.role = in.role;
  GivenEmbedding given{in.encoder, Eigen::Map<const Embedding>(in.values.data(), in.dim)};
  enqueue_frame(*processor, std::move(frame), where, waited_ns, std::move(given));
}

void Daemon::on_bot_core(const std::string& stream, const bot_core::image_t& image,
                         const bus::Received& where) {
  const ErrorContext context{stream, "", -1, where.channel};
  StreamProcessor* processor = stream_for(stream, context);
  if (processor == nullptr) return;
  const std::int64_t waited_ns = arrival_wait_ns(where);
  const std::int8_t role =
      processor->recording_auto_demo() ? uvd::frame_t::ROLE_DEMO : uvd::frame_t::ROLE_LIVE;
  if (dropped_late(*processor, role, waited_ns) || !admit(*processor, context)) return;
  processor->count_received();
  if (image.size > config_.max_frame_bytes) {
    processor->count_rejected();
    outputs_.error({stream, "", -1, where.channel}, ErrorCode::kTooLarge,
                   fmt::format("size: {} bytes is over max-frame-bytes = {}", image.size,
                               config_.max_frame_bytes));
    return;
  }
  const StreamProcessor::AutoFrame next = processor->next_auto_frame();
  uvd::frame_t frame{};
  frame.utime = image.utime;
  frame.stream = stream;
  frame.episode = next.episode;
  frame.frame_index = next.index;
  frame.role = next.role;
  try {
    frame.image = proto::from_bot_core(image);
  } catch (const std::exception& e) {
    processor->count_rejected();
    if (next.role == uvd::frame_t::ROLE_DEMO)
      processor->count_dropped_demo(next.episode, next.index);
    outputs_.error({stream, next.episode, frame.frame_index, where.channel},
                   ErrorCode::kDecodeFailed, e.what());
    return;
  }
  enqueue_frame(*processor, std::move(frame), where, waited_ns);
}

void Daemon::enqueue_frame(StreamProcessor& processor, uvd::frame_t frame,
                           const bus::Received& where, std::int64_t waited_ns,
                           std::optional<GivenEmbedding> given) {
  const std::string episode = frame.episode;
  const int index = frame.frame_index;
  const bool demo = frame.role == uvd::frame_t::ROLE_DEMO;
  // Past the budget's share for demo frames; live frames are bounded by count and served.
  if (demo) {
    if (auto why = memory_.demo_frame_refusal()) {
      processor.count_dropped_demo(episode, index);
      outputs_.error({processor.stream(), episode, index, where.channel}, ErrorCode::kOverMemory,
                     *why);
      return;
    }
  }
  switch (queue_.push(processor.lane(), FrameJob{std::move(frame), where.channel, where.recv_ns,
                                                 waited_ns, std::move(given)})) {
    case PushResult::kQueued:
      break;
    case PushResult::kQueuedDroppedOldest:
      processor.count_dropped_live();
      break;
    case PushResult::kRejectedFull:
      processor.count_dropped_demo(episode, index);
      outputs_.error({processor.stream(), episode, index, where.channel}, ErrorCode::kDemoOverflow,
                     fmt::format("frame dropped: the demo queue of stream '{}' is full ({} frames "
                                 "waiting); it is reported missing in the subgoal list",
                                 processor.stream(), config_.demo_queue));
      break;
    case PushResult::kRejectedBytes:
      if (!demo) {  // only demo frames and controls fill it: newest wins for live ones
        processor.count_dropped_live();
        break;
      }
      processor.count_dropped_demo(episode, index);
      outputs_.error({processor.stream(), episode, index, where.channel}, ErrorCode::kDemoOverflow,
                     fmt::format("frame dropped: the queue of stream '{}' holds stream-queue-bytes "
                                 "= {} bytes; it is reported missing in the subgoal list",
                                 processor.stream(), config_.stream_queue_bytes));
      break;
    case PushResult::kRejectedStopping:
      processor.count_rejected();
      outputs_.error({processor.stream(), episode, index, where.channel}, ErrorCode::kShuttingDown,
                     "frame refused: uvdd is shutting down");
      if (demo) processor.count_dropped_demo(episode, index);
      break;
  }
}

void Daemon::on_control(const uvd::control_t& control, const bus::Received& where) {
  const ErrorContext context{control.stream, control.episode, -1, where.channel};
  const bool library_command = control.command == uvd::control_t::COMMAND_LIST_TASKS ||
                               control.command == uvd::control_t::COMMAND_GET_TASK ||
                               control.command == uvd::control_t::COMMAND_DELETE_TASK;
  if (library_command && !answers_library_) return;  // another daemon of the fleet answers
  switch (control.command) {
    case uvd::control_t::COMMAND_LIST_TASKS:
      library_.request(control, where);
      return;
    case uvd::control_t::COMMAND_GET_TASK:
      request_task_subgoals(control, where);
      return;
    case uvd::control_t::COMMAND_DELETE_TASK: {
      if (!library_.admit_delete(control, where)) return;
      if (auto problem = proto::task_id_problem(control.task_id)) {
        outputs_.error(context, ErrorCode::kBadTaskId, "task_id: " + *problem);
        return;
      }
      try {
        if (!tasks_.remove(control.task_id)) {
          outputs_.error(context, ErrorCode::kUnknownTask,
                         fmt::format("task_id: no task '{}' in the library", control.task_id));
          return;
        }
      } catch (const StorageError& e) {
        outputs_.error(context, ErrorCode::kStorageFailed, e.what());
        return;
      }
      spdlog::info("task '{}' deleted", control.task_id);
      publish_tasks();
      return;
    }
    case uvd::control_t::COMMAND_BEGIN_DEMO:
    case uvd::control_t::COMMAND_END_DEMO:
    case uvd::control_t::COMMAND_SET_TASK:
    case uvd::control_t::COMMAND_RESET:
      break;
    default:
      // Reported once in a fleet: by the stream's daemon, or the library's if none is named.
      if (control.stream.empty() ? answers_library_ : serves(control.stream))
        outputs_.error(context, ErrorCode::kBadCommand,
                       fmt::format("command: unknown value {}", int{control.command}));
      return;
  }
  StreamProcessor* processor = processor_for(control.stream, context);
  if (processor == nullptr) return;
  // A refused SET_TASK also ends the task the stream followed: its worker checks its ids.
  if (const Problem problem = control.command == uvd::control_t::COMMAND_SET_TASK
                                  ? std::nullopt
                                  : episode_problem(control.episode)) {
    processor->count_rejected();
    outputs_.error(context, problem->first, problem->second);
    return;
  }
  uvd::control_t command = control;
  processor->on_control_received(command);
  if (queue_.push(processor->lane(), ControlJob{std::move(command), where.channel, false,
                                                where.recv_ns}) != PushResult::kQueued)
    outputs_.error(context, ErrorCode::kShuttingDown, "command refused: uvdd is shutting down");
}

void Daemon::request_task_subgoals(const uvd::control_t& control, const bus::Received& where) {
  // Errors name the task in the episode field: the task id is the demo's episode id.
  const ErrorContext context{control.stream, control.task_id, -1, where.channel};
  if (auto problem = proto::task_id_problem(control.task_id)) {
    outputs_.error(context, ErrorCode::kBadTaskId, "task_id: " + *problem);
    return;
  }
  if (!control.stream.empty()) {
    if (auto problem = proto::stream_id_problem(control.stream)) {
      outputs_.error(context, ErrorCode::kBadStream, "stream: " + *problem);
      return;
    }
  }
  library_.request(control, where);
}

void Daemon::publish_tasks() { library_.announce(); }

void Daemon::close_idle_demos() {
  const std::int64_t now = steady_ns();
  for (auto& [id, processor] : streams_) {
    const std::optional<std::string> episode = processor->demo_to_close(now);
    if (!episode) continue;
    uvd::control_t end{};
    end.utime = bus::now_utime();
    end.stream = id;
    end.command = uvd::control_t::COMMAND_END_DEMO;
    end.episode = *episode;
    end.num_frames = -1;
    spdlog::warn("stream {}: demo '{}' idle for {} s, closing it", id, *episode,
                 config_.demo_idle_timeout);
    queue_.push(processor->lane(), ControlJob{end, outputs_.channels().control, true});
  }
}

void Daemon::evict(std::map<std::string, std::unique_ptr<StreamProcessor>>::iterator it,
                   const std::string& why) {
  it->second->abandon_demo("stream evicted: " + why);
  queue_.forget(it->second->lane());
  spdlog::info("stream '{}' evicted: {}", it->first, why);
  streams_.erase(it);
  ++streams_evicted_;
}

bool Daemon::make_room(std::int64_t now) {
  // The unbound stream idle the longest whose lane is idle (no job waiting or running; only
  // this thread queues jobs).
  auto oldest = streams_.end();
  for (auto it = streams_.begin(); it != streams_.end(); ++it) {
    const StreamProcessor& p = *it->second;
    if (p.bound() || !queue_.idle(it->second->lane())) continue;
    if (oldest == streams_.end() || p.idle_ns(now) > oldest->second->idle_ns(now)) oldest = it;
  }
  if (oldest == streams_.end()) return false;
  evict(oldest, "max-streams reached; it never followed a task or began a demo");
  return true;
}

void Daemon::evict_idle_streams() {
  const std::int64_t now = steady_ns();
  const auto bound_ns = static_cast<std::int64_t>(config_.stream_idle_timeout * 1e9);
  const auto unbound_ns = static_cast<std::int64_t>(config_.unbound_stream_idle_timeout * 1e9);
  for (auto it = streams_.begin(); it != streams_.end();) {
    StreamProcessor& processor = *it->second;
    const bool bound = processor.bound();
    if (processor.idle_ns(now) < (bound ? bound_ns : unbound_ns) ||
        !queue_.idle(processor.lane())) {
      ++it;
      continue;
    }
    const auto next = std::next(it);
    evict(it, fmt::format("no input for {} s ({})",
                          bound ? config_.stream_idle_timeout : config_.unbound_stream_idle_timeout,
                          bound ? "stream-idle-timeout" : "unbound-stream-idle-timeout"));
    it = next;
  }
}

void Daemon::log_late_drops() {
  for (auto& [id, processor] : streams_) {
    const auto [dropped, oldest_ns] = processor->take_late_drops();
    if (dropped > 0)
      spdlog::warn(
          "stream {}: {} live frame(s) dropped, older than live-frame-deadline-ms = {} "
          "(the oldest {:.2f} s): not answered late",
          id, dropped, config_.live_frame_deadline_ms, static_cast<double>(oldest_ns) * 1e-9);
  }
}

void Daemon::publish_status() {
  const auto now = std::chrono::steady_clock::now();
  const double period = std::chrono::duration<double>(now - last_status_).count();
  last_status_ = now;
  uvd::status_t status{};
  status.utime = bus::now_utime();
  status.uptime_s = std::chrono::duration<double>(now - started_).count();
  status.daemon_id = daemon_id_;
  status.shard_index = shard_.index;
  status.shard_count = shard_.count;
  status.stream_patterns = fmt::format("{}", fmt::join(config_.streams, " "));
  status.answers_library = answers_library_;
  status.encoder = encoder_.fingerprint();
  status.dim = encoder_.dim();
  status.workers = config_.workers;
  status.num_tasks = tasks_.size();
  status.errors = outputs_.errors();
  for (auto& [id, processor] : streams_)
    status.streams.push_back(processor->status(queue_.depth(processor->lane()), period));
  status.num_streams = static_cast<int>(status.streams.size());
  log_late_drops();
  status.streams_evicted = streams_evicted_;
  status.errors_suppressed = outputs_.errors_suppressed();
  outputs_.status(status);
}

void Daemon::poll(int timeout_ms) {
  bus_.handle(timeout_ms);
  if (std::chrono::steady_clock::now() - last_status_ >= std::chrono::seconds(1)) {
    close_idle_demos();
    evict_idle_streams();
    publish_status();
  }
}

void Daemon::run(const std::function<bool()>& stop) {
  while (!stop()) poll(100);
  spdlog::info("uvdd: stopping, finishing received work");
  // What already reached this host was sent before the stop: take it in too (until the bus
  // has been quiet for 50 ms).
  while (bus_.handle(50) > 0) {
  }
  shutdown();
}

void Daemon::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  library_.stop();
  queue_.stop(static_cast<std::int64_t>(config_.shutdown_timeout * 1e9));
  for (auto& worker : workers_) worker.join();
  workers_.clear();
  if (const auto [jobs, demo_frames] = queue_.discarded(); jobs > 0)
    spdlog::warn("uvdd: shutdown-timeout = {} s passed: {} queued jobs discarded ({} demo frames)",
                 config_.shutdown_timeout, jobs, demo_frames);
  for (auto& [id, processor] : streams_) processor->abandon_demo("uvdd stopped before END_DEMO");
  publish_status();
  spdlog::info("uvdd: stopped");
}

}  // namespace uvd::uvdd
