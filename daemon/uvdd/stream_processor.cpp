/// @file StreamProcessor: the per-stream pipeline.

#include "daemon/uvdd/stream_processor.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>

#include "daemon/uvdd/subgoal_list.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/image_codec.h"
#include "uvd/control_t.hpp"

namespace uvd::uvdd {
namespace {

using bus::steady_ns;

std::string gap_text(const FrameGap& gap) {
  return gap.first == gap.last ? fmt::format("frame {} never arrived", gap.first)
                               : fmt::format("frames {}..{} never arrived", gap.first, gap.last);
}

}  // namespace

bool ActiveDemos::claim(const std::string& episode) {
  std::lock_guard<std::mutex> lock(mutex_);
  return episodes_.insert(episode).second;
}

void ActiveDemos::release(const std::string& episode) {
  std::lock_guard<std::mutex> lock(mutex_);
  episodes_.erase(episode);
}

StreamProcessor::StreamProcessor(std::string stream, Services& services)
    : stream_(std::move(stream)),
      services_(services),
      limits_(services.limits),
      last_input_ns_(steady_ns()),
      admission_(TokenBucket::full(1e9, steady_ns())) {  // capped to the burst on first use
  lane_.processor = this;
  if (const auto cap = services.stream_max_pixels.find(stream_);
      cap != services.stream_max_pixels.end())
    limits_.max_pixels = cap->second;
}

void StreamProcessor::set_open_demo(std::optional<std::string> episode) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  open_demo_ = std::move(episode);
  idle_close_queued_ = false;
}

std::optional<std::string> StreamProcessor::demo_to_close(std::int64_t now_ns) {
  if (static_cast<double>(idle_ns(now_ns)) < services_.demo_idle_timeout_s * 1e9)
    return std::nullopt;
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!open_demo_ || idle_close_queued_) return std::nullopt;
  idle_close_queued_ = true;
  return open_demo_;
}

void StreamProcessor::error(const ErrorContext& where, ErrorCode code, const std::string& text) {
  services_.outputs.error(where, code, text);
}

void StreamProcessor::run(Job& job) noexcept {
  try {
    if (auto* frame = std::get_if<FrameJob>(&job)) {
      run_frame(*frame);
    } else {
      run_control(std::get<ControlJob>(job));
    }
  } catch (const std::exception& e) {
    // Every expected failure is reported where it happens; this is the last line of defence.
    ++rejected_;
    try {
      error({stream_, "", -1, ""}, ErrorCode::kInternalError, e.what());
    } catch (...) {
    }
  } catch (...) {
    ++rejected_;
  }
  // What this stream's demo holds now: a demo that ended during the job (decomposed, its task
  // stored and counted among the loaded tasks) was counted until here.
  count_demo_bytes(demo_ ? demo_->memory_bytes() : 0);
}

StreamProcessor::AutoFrame StreamProcessor::next_auto_frame() {
  if (auto_demo_) return {uvd::frame_t::ROLE_DEMO, *auto_demo_, auto_demo_index_++};
  return {uvd::frame_t::ROLE_LIVE, "", auto_live_index_++};
}

void StreamProcessor::on_control_received(uvd::control_t& control) {
  switch (control.command) {
    case uvd::control_t::COMMAND_BEGIN_DEMO:
      auto_demo_ = control.episode;
      auto_demo_index_ = 0;
      break;
    case uvd::control_t::COMMAND_END_DEMO:
      if (auto_demo_ != control.episode) break;
      if (control.num_frames < 0 && auto_demo_index_ > 0) control.num_frames = auto_demo_index_;
      auto_demo_.reset();
      break;
    case uvd::control_t::COMMAND_RESET:
      auto_demo_.reset();
      break;
    default:
      break;
  }
}

void StreamProcessor::count_dropped_demo(const std::string& episode, int frame_index) {
  ++dropped_;
  std::lock_guard<std::mutex> lock(state_mutex_);
  dropped_demo_frames_[episode].push_back(frame_index);
}

bool StreamProcessor::dropped_stale(const FrameJob& job) {
  // Its wait in the socket buffer plus since its intake: a goal for it would come too late.
  const std::int64_t age_ns = job.arrival_wait_ns + (steady_ns() - job.recv_ns);
  if (!past_deadline(age_ns)) return false;
  count_late_live(age_ns);
  return true;
}

void StreamProcessor::count_late_live(std::int64_t age_ns) {
  ++dropped_;
  ++late_dropped_;
  std::int64_t oldest = oldest_late_ns_.load();
  while (age_ns > oldest && !oldest_late_ns_.compare_exchange_weak(oldest, age_ns)) {
  }
}

std::pair<std::int64_t, std::int64_t> StreamProcessor::take_late_drops() {
  return {late_dropped_.exchange(0), oldest_late_ns_.exchange(0)};
}

void StreamProcessor::take_dropped_demo_frames() {
  if (!demo_) return;
  std::vector<int> dropped;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    const auto it = dropped_demo_frames_.find(demo_->episode());
    if (it == dropped_demo_frames_.end()) return;
    dropped = std::move(it->second);
    dropped_demo_frames_.erase(it);
  }
  for (const int index : dropped) demo_->mark_missing(index, true);
}

void StreamProcessor::run_frame(FrameJob& job) {
  const uvd::frame_t& frame = job.frame;
  const ErrorContext where{stream_, frame.episode, frame.frame_index, job.channel};
  if (frame.role == uvd::frame_t::ROLE_LIVE && dropped_stale(job)) return;
  cv::Mat rgb;  // empty for an embedding the sender computed
  Embedding embedding;
  std::string encoder;
  if (job.given) {
    embedding = std::move(job.given->values);
    encoder = std::move(job.given->encoder);
  } else {
    try {
      rgb = proto::decode(frame.image, limits_);
      embedding = services_.encoder.encode_one(rgb);
    } catch (const std::exception& e) {
      ++rejected_;
      if (frame.role == uvd::frame_t::ROLE_DEMO && demo_ && demo_->episode() == frame.episode)
        demo_->mark_missing(frame.frame_index, false);
      error(where, ErrorCode::kDecodeFailed, e.what());
      return;
    }
    encoder = services_.encoder.fingerprint();
  }
  ++decoded_;

  uvd::embedding_t out{};
  out.utime = bus::now_utime();
  out.frame_utime = frame.utime;
  out.stream = stream_;
  out.episode = frame.episode;
  out.frame_index = frame.frame_index;
  out.encoder = encoder;
  out.dim = static_cast<int>(embedding.size());
  out.values.assign(embedding.data(), embedding.data() + embedding.size());
  services_.outputs.embedding(out);

  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    role_ = frame.role;
    episode_ = frame.episode;
  }
  if (frame.role == uvd::frame_t::ROLE_DEMO) {
    on_demo_frame(job, rgb, embedding, encoder);
  } else if (frame.role == uvd::frame_t::ROLE_LIVE) {
    on_live_frame(job, embedding, encoder);
  }
  latency_.add(steady_ns() - job.recv_ns);
}

void StreamProcessor::on_demo_frame(const FrameJob& job, const cv::Mat& rgb,
                                    const Embedding& embedding, const std::string& encoder) {
  const uvd::frame_t& frame = job.frame;
  const ErrorContext where{stream_, frame.episode, frame.frame_index, job.channel};
  if (!demo_ || demo_->episode() != frame.episode) {
    ++rejected_;
    if (report_refused_demo(where, frame.episode)) return;
    error(where, ErrorCode::kNoDemo,
          demo_ ? fmt::format("episode: '{}' is not the demo being recorded on this stream ('{}')",
                              frame.episode, demo_->episode())
                : fmt::format("episode: no demo '{}' was begun on this stream (send BEGIN_DEMO "
                              "first)",
                              frame.episode));
    return;
  }
  take_dropped_demo_frames();
  std::optional<FrameGap> gap;
  try {
    gap = demo_->add(
        frame.frame_index, encoder, embedding.data(), static_cast<int>(embedding.size()),
        rgb.empty() ? uvd::image_data_t{} : proto::thumbnail(rgb, services_.thumbnail_size));
  } catch (const proto::ProtocolError& e) {
    ++rejected_;
    error(where, e.code(), e.what());
    return;
  }
  if (gap)
    error(where, ErrorCode::kDemoGap, gap_text(*gap) + " before this frame; recorded as missing");
  const std::int64_t now = steady_ns();
  if (services_.provisional_interval_s > 0 &&
      now - last_provisional_ns_ >=
          static_cast<std::int64_t>(services_.provisional_interval_s * 1e9))
    publish_provisional(now);
}

void StreamProcessor::publish_provisional(std::int64_t now_ns) {
  last_provisional_ns_ = now_ns;
  try {
    uvd::subgoals_t list = demo_->subgoals(false);
    list.stream = stream_;
    services_.outputs.subgoals(list);
  } catch (const proto::ProtocolError& e) {
    spdlog::debug("stream {}: no provisional subgoals: {}", stream_, e.what());
  }
}

void StreamProcessor::on_live_frame(const FrameJob& job, const Embedding& embedding,
                                    const std::string& encoder) {
  const uvd::frame_t& frame = job.frame;
  const ErrorContext where{stream_, frame.episode, frame.frame_index, job.channel};
  if (!follower_) {
    ++rejected_;
    ++no_task_frames_;
    error(where, ErrorCode::kNoTask,
          fmt::format("stream: follows no task; send SET_TASK first (the embedding was still "
                      "published; {} live frame(s) of this stream refused so far)",
                      no_task_frames_.load()));
    return;
  }
  // Checked again: the process may have been stopped (SIGSTOP) while it decoded this frame.
  if (dropped_stale(job)) return;
  const FollowSpec& spec = follower_->spec();
  if (encoder != spec.encoder || embedding.size() != spec.subgoals.cols()) {
    ++rejected_;
    error(where, ErrorCode::kEncoderMismatch,
          fmt::format(
              "encoder: this frame's embedding is {} ({}-d), the subgoals of {} are {} "
              "({}-d); embeddings of different encoders are not comparable",
              encoder, embedding.size(),
              spec.task_id.empty() ? "the inline subgoal images" : "task '" + spec.task_id + "'",
              spec.encoder, spec.subgoals.cols()));
    return;
  }
  uvd::goal_t goal = follower_->step(frame.episode, embedding);
  goal.utime = bus::now_utime();
  goal.frame_utime = frame.utime;
  goal.stream = stream_;
  goal.episode = frame.episode;
  goal.frame_index = frame.frame_index;
  goal.latency_us = (steady_ns() - job.recv_ns) / 1000;
  services_.outputs.goal(goal);
  std::lock_guard<std::mutex> lock(state_mutex_);
  goal_index_ = goal.next_goal_index;
  num_goals_ = goal.num_goals;
  normalized_distance_ = goal.normalized_distance;
  reward_ = goal.reward.total;
}

void StreamProcessor::run_control(const ControlJob& job) {
  switch (job.control.command) {
    case uvd::control_t::COMMAND_BEGIN_DEMO:
      begin_demo(job);
      break;
    case uvd::control_t::COMMAND_END_DEMO:
      end_demo(job);
      break;
    case uvd::control_t::COMMAND_SET_TASK:
      set_task(job);
      break;
    case uvd::control_t::COMMAND_RESET: {
      if (follower_) follower_->reset();
      refused_demo_.reset();
      if (demo_) {
        error({stream_, demo_->episode(), -1, job.channel}, ErrorCode::kDemoAbandoned,
              "RESET: the demo being recorded was discarded, not stored");
        services_.demos.release(demo_->episode());
        demo_.reset();
        set_open_demo(std::nullopt);
      }
      spdlog::info("stream {}: reset", stream_);
      break;
    }
    default:
      error({stream_, job.control.episode, -1, job.channel}, ErrorCode::kBadCommand,
            fmt::format("command: {} is not a per-stream command", int{job.control.command}));
  }
}

void StreamProcessor::begin_demo(const ControlJob& job) {
  const std::string& episode = job.control.episode;
  const ErrorContext where{stream_, episode, -1, job.channel};
  last_stored_demo_.clear();  // an END_DEMO from now on belongs to this demo, not the last one
  refused_demo_.reset();
  if (auto problem = proto::task_id_problem(episode)) {
    refuse_demo(where, ErrorCode::kBadTaskId, "episode: " + *problem + " (it becomes the task id)");
    return;
  }
  if (services_.tasks.contains(episode)) {
    refuse_demo(
        where, ErrorCode::kTaskExists,
        fmt::format("episode: task '{}' already exists; delete it first or use a new id", episode));
    return;
  }
  if (demo_ && demo_->episode() == episode) {
    error(where, ErrorCode::kDemoActive,
          fmt::format("episode: demo '{}' is already being recorded", episode));
    return;
  }
  // Before the budget is hit: the demos already open can still end, live frames are served.
  if (auto why = services_.memory.new_demo_refusal()) {
    refuse_demo(where, ErrorCode::kOverMemory, *why);
    return;
  }
  if (!services_.demos.claim(episode)) {
    refuse_demo(where, ErrorCode::kDemoActive,
                fmt::format("episode: demo '{}' is being recorded on another stream", episode));
    return;
  }
  if (demo_) {
    error({stream_, demo_->episode(), -1, job.channel}, ErrorCode::kDemoAbandoned,
          fmt::format("BEGIN_DEMO '{}': the unfinished demo was discarded, not stored", episode));
    services_.demos.release(demo_->episode());
  }
  demo_.emplace(episode, services_.decompose, services_.max_demo_frames);
  bound_.store(true, std::memory_order_relaxed);
  set_open_demo(episode);
  take_dropped_demo_frames();
  last_provisional_ns_ = steady_ns();
  spdlog::info("stream {}: recording demo '{}'", stream_, episode);
}

void StreamProcessor::refuse_demo(const ErrorContext& where, ErrorCode code,
                                  const std::string& text) {
  error(where, code, text);
  refused_demo_ = RefusedDemo{where.episode, code, text};
}

bool StreamProcessor::report_refused_demo(const ErrorContext& where, const std::string& episode) {
  if (!refused_demo_ || refused_demo_->episode != episode) return false;
  error(where, refused_demo_->code,
        refused_demo_->text + " (its BEGIN_DEMO was refused: nothing of it is recorded)");
  return true;
}

void StreamProcessor::publish_final_list(const uvd::subgoals_t& list) {
  // Stamped before publishing: on loopback a sender gets the list and repeats END_DEMO within
  // microseconds, and that repeat must count as sent after it saw the list.
  last_list_published_ns_ = steady_ns();
  services_.outputs.subgoals(list);
}

bool StreamProcessor::repeat_stored_demo(const ControlJob& job) {
  if (demo_ || job.control.episode != last_stored_demo_) return false;
  const std::shared_ptr<const StoredTask> task = services_.tasks.get(job.control.episode);
  if (!task) return false;
  // A repeat that arrived before the list was last published was sent before its sender could
  // see it (a long demo takes a while): that publication answers it. Without this, repeats
  // queued behind a long demo would each send all its pages again.
  if (job.recv_ns != 0 && job.recv_ns < last_list_published_ns_) return true;
  publish_final_list(stored_task_subgoals(*task, stream_));
  spdlog::info("stream {}: END_DEMO '{}' repeated: the stored task's subgoals sent again", stream_,
               job.control.episode);
  return true;
}

void StreamProcessor::end_demo(const ControlJob& job) {
  const std::string& episode = job.control.episode;
  const ErrorContext where{stream_, episode, -1, job.channel};
  if (!demo_ || demo_->episode() != episode) {
    // An idle close finds the demo gone if END_DEMO or RESET came meanwhile. END_DEMO is
    // idempotent: a sender that missed the answer may repeat it.
    if (job.idle_close || repeat_stored_demo(job) || report_refused_demo(where, episode)) return;
    error(where, ErrorCode::kNoDemo,
          fmt::format("episode: no demo '{}' is being recorded on this stream", episode));
    return;
  }
  take_dropped_demo_frames();
  DemoRecorder demo = std::move(*demo_);
  demo_.reset();
  set_open_demo(std::nullopt);
  services_.demos.release(episode);
  const int num_frames = job.control.num_frames;
  if (num_frames > services_.max_demo_frames)
    error(where, ErrorCode::kDemoTooLong,
          fmt::format("num_frames: {} is beyond max-demo-frames = {}; frames from {} on were not "
                      "recorded",
                      num_frames, services_.max_demo_frames, services_.max_demo_frames));
  if (auto gap = demo.close(num_frames))
    error(where, ErrorCode::kDemoGap,
          gap_text(*gap) + " at the end of the demo; recorded as missing");

  uvd::subgoals_t list{};
  try {
    list = demo.subgoals(true);
  } catch (const proto::ProtocolError& e) {
    error(where, e.code(), e.what());
    return;
  }
  list.stream = stream_;
  const double missing = demo.missing_fraction();
  const bool too_incomplete = missing > services_.max_missing_fraction;
  if (!too_incomplete) {
    try {
      services_.tasks.put(demo.task(list, list.utime));
      list.stored = true;
      last_stored_demo_ = episode;
    } catch (const TaskExistsError& e) {
      // Another daemon sharing the data directory stored this id since BEGIN_DEMO: its task
      // stays, this demo is refused.
      error(where, ErrorCode::kTaskExists,
            fmt::format("episode: task '{}' not stored: {}", episode, e.what()));
    } catch (const std::exception& e) {
      error(where, ErrorCode::kStorageFailed,
            fmt::format("task '{}' not stored: {}", episode, e.what()));
    }
  }
  if (job.idle_close)
    error(where, ErrorCode::kDemoTimeout,
          fmt::format("END_DEMO never arrived: no input for {} s (demo-idle-timeout), so the demo "
                      "was closed with the {} frames received{}",
                      services_.demo_idle_timeout_s, list.num_frames,
                      list.stored ? " and stored" : "; it was not stored"));
  if (too_incomplete) {
    error(where, ErrorCode::kDemoIncomplete,
          fmt::format("demo refused, not stored: {} of {} frames ({:.1f}%) are missing ({} dropped "
                      "on a full queue or past max-memory), more than max-missing-fraction = {}",
                      list.num_missing, list.num_missing + list.num_frames, 100 * missing,
                      list.num_dropped, services_.max_missing_fraction));
  } else if (list.num_missing > 0) {
    error(where, ErrorCode::kDemoIncomplete,
          fmt::format(
              "{} frame(s) missing ({} dropped on a full queue or past max-memory); the subgoals "
              "use the {} frames received",
              list.num_missing, list.num_dropped, list.num_frames));
  }
  // Its task is stored (and counted among the loaded tasks): what the recorder held is given
  // back before its sender hears of it and begins another demo.
  count_demo_bytes(0);
  publish_final_list(list);
  if (list.stored && services_.announce_tasks) services_.outputs.tasks(task_list(services_.tasks));
  spdlog::info("stream {}: demo '{}' ended: {} frames, {} subgoals{}", stream_, episode,
               list.num_frames, list.num_subgoals, list.stored ? ", stored" : "");
}

void StreamProcessor::set_task(const ControlJob& job) {
  const uvd::control_t& c = job.control;
  const ErrorContext where{stream_, c.episode, -1, job.channel};
  FollowSpec spec;
  const bool resolved = ids_acceptable(c, where) && resolve_modes(c, where, spec) &&
                        (c.task_id.empty() ? encode_inline_subgoals(c, where, spec)
                                           : resolve_stored_task(c, where, spec));
  if (!resolved) {
    // The sender got the refusal (error_t); the stream follows no task rather than the one
    // before, so nobody goes on receiving goals and rewards of a task that was not asked for.
    if (follower_)
      spdlog::warn("stream {}: SET_TASK refused; it no longer follows task '{}'", stream_,
                   follower_->spec().task_id);
    follower_.reset();
    std::lock_guard<std::mutex> lock(state_mutex_);
    task_id_.clear();
    goal_index_ = -1;
    num_goals_ = 0;
    return;
  }
  follower_.emplace(std::move(spec), services_.relay, services_.reward);
  bound_.store(true, std::memory_order_relaxed);
  uvd::following_t ack{};
  ack.utime = bus::now_utime();
  ack.request_utime = c.utime;
  ack.stream = stream_;
  ack.task_id = follower_->spec().task_id;
  ack.goal_mode = follower_->spec().goal_mode;
  ack.reward_mode = follower_->spec().reward_mode;
  ack.num_goals = static_cast<int>(follower_->spec().subgoals.rows());
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    task_id_ = ack.task_id;
    goal_index_ = 0;
    num_goals_ = 0;
  }
  services_.outputs.following(ack);
  spdlog::info("stream {}: following {}", stream_,
               c.task_id.empty() ? fmt::format("{} inline subgoals", c.num_subgoal_images)
                                 : "task '" + c.task_id + "'");
}

bool StreamProcessor::ids_acceptable(const uvd::control_t& c, const ErrorContext& where) {
  std::optional<std::string> problem;
  if (!c.episode.empty()) {
    if (auto bad = proto::task_id_problem(c.episode)) problem = "episode: " + *bad;
  }
  if (!problem && !c.task_id.empty()) {
    if (auto bad = proto::task_id_problem(c.task_id)) problem = "task_id: " + *bad;
  }
  if (!problem) return true;
  ++rejected_;
  error(where, ErrorCode::kBadTaskId, *problem);
  return false;
}

bool StreamProcessor::resolve_modes(const uvd::control_t& c, const ErrorContext& where,
                                    FollowSpec& spec) {
  spec.goal_mode =
      c.goal_mode == uvd::control_t::GOAL_MODE_DEFAULT ? services_.default_goal_mode : c.goal_mode;
  spec.reward_mode = c.reward_mode == uvd::control_t::REWARD_MODE_DEFAULT
                         ? services_.default_reward_mode
                         : c.reward_mode;
  if (spec.goal_mode < uvd::control_t::GOAL_MODE_BUDGETED ||
      spec.goal_mode > uvd::control_t::GOAL_MODE_NEAREST) {
    error(where, ErrorCode::kBadField,
          fmt::format("goal_mode: unknown value {}", int{c.goal_mode}));
    return false;
  }
  if (spec.reward_mode != uvd::control_t::REWARD_MODE_UVD &&
      spec.reward_mode != uvd::control_t::REWARD_MODE_FINAL_GOAL) {
    error(where, ErrorCode::kBadField,
          fmt::format("reward_mode: unknown value {}", int{c.reward_mode}));
    return false;
  }
  return true;
}

bool StreamProcessor::resolve_stored_task(const uvd::control_t& c, const ErrorContext& where,
                                          FollowSpec& spec) {
  spec.task = services_.tasks.get(c.task_id);
  if (!spec.task) {
    error(where, ErrorCode::kUnknownTask,
          fmt::format("task_id: no task '{}' in the library", c.task_id));
    return false;
  }
  // Any encoder: the stream's live inputs are checked against it, whether uvdd embeds them or
  // the sender does (frame_embedding_t).
  spec.task_id = c.task_id;
  spec.encoder = spec.task->record.encoder;
  spec.subgoals = spec.task->subgoals;
  spec.budgets = spec.task->budgets;
  for (const int row : spec.task->record.subgoals)
    spec.goal_frames.push_back(spec.task->record.frame_indices[row]);
  return true;
}

bool StreamProcessor::encode_inline_subgoals(const uvd::control_t& c, const ErrorContext& where,
                                             FollowSpec& spec) {
  if (c.num_subgoal_images < 1) {
    error(where, ErrorCode::kBadField,
          "task_id/subgoal_images: give a stored task id or at least one subgoal image");
    return false;
  }
  if (spec.goal_mode != uvd::control_t::GOAL_MODE_DISTANCE) {
    error(where, ErrorCode::kBadField,
          "goal_mode: inline subgoal images have no budgets and no demo frames; use "
          "GOAL_MODE_DISTANCE");
    return false;
  }
  spec.encoder = services_.encoder.fingerprint();
  spec.subgoals.resize(c.num_subgoal_images, services_.encoder.dim());
  for (int k = 0; k < c.num_subgoal_images; ++k) {
    try {
      spec.subgoals.row(k) =
          services_.encoder.encode_one(proto::decode(c.subgoal_images[k], limits_)).transpose();
    } catch (const std::exception& e) {
      error(where, ErrorCode::kDecodeFailed, fmt::format("subgoal_images[{}]: {}", k, e.what()));
      return false;
    }
    spec.goal_frames.push_back(-1);
  }
  return true;
}

void StreamProcessor::abandon_demo(const std::string& why) {
  if (!demo_) return;
  spdlog::warn("stream {}: demo '{}' with {} frames not stored: {}", stream_, demo_->episode(),
               demo_->num_frames(), why);
  services_.demos.release(demo_->episode());
  demo_.reset();
  count_demo_bytes(0);
  set_open_demo(std::nullopt);
}

void StreamProcessor::count_demo_bytes(std::int64_t bytes) {
  services_.demos.add_bytes(bytes - demo_bytes_);
  demo_bytes_ = bytes;
}

uvd::stream_status_t StreamProcessor::status(int queue_depth, double period_s) {
  uvd::stream_status_t s{};
  s.stream = stream_;
  s.received = received_.load();
  s.decoded = decoded_.load();
  s.rejected = rejected_.load();
  s.no_task_frames = no_task_frames_.load();
  s.dropped = dropped_.load();
  s.queue_depth = queue_depth;
  s.fps = period_s > 0 ? static_cast<double>(s.decoded - decoded_at_last_status_) / period_s : 0;
  decoded_at_last_status_ = s.decoded;
  s.latency_p50_ms = latency_.percentile_ms(50);
  s.latency_p99_ms = latency_.percentile_ms(99);
  std::lock_guard<std::mutex> lock(state_mutex_);
  s.role = role_;
  s.episode = episode_;
  s.task_id = task_id_;
  s.goal_index = goal_index_;
  s.num_goals = num_goals_;
  s.normalized_distance = normalized_distance_;
  s.reward = reward_;
  return s;
}

}  // namespace uvd::uvdd
