#pragma once
/// @file uvdd: takes frames and commands off the bus, runs streams on a worker pool, publishes
/// results and a 1 Hz heartbeat.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bot_core/image_t.hpp"
#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "daemon/uvdd/config.h"
#include "daemon/uvdd/library.h"
#include "daemon/uvdd/memory_budget.h"
#include "daemon/uvdd/outputs.h"
#include "daemon/uvdd/stream_processor.h"
#include "daemon/uvdd/task_store.h"
#include "daemon/uvdd/work_queue.h"
#include "uvd/control_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::uvdd {

/// The daemon. Construct, then run() until the stop predicate is true.
class Daemon {
 public:
  /// Subscribes on `bus` and starts the workers. Throws std::invalid_argument for a bad config.
  Daemon(const Config& config, bus::Bus& bus, encode::Encoder& encoder, TaskStore& tasks);
  /// Stops the workers (after draining) if run() did not.
  ~Daemon();

  /// Dispatches bus messages and publishes the heartbeat until `stop()` returns true; then
  /// takes in the messages already waiting, finishes every queued job, publishes a last
  /// heartbeat and returns.
  void run(const std::function<bool()>& stop);
  /// Dispatches bus messages for up to `timeout_ms` and publishes the heartbeat when due
  /// (for tests that drive the daemon step by step).
  void poll(int timeout_ms);
  /// Finishes queued work and joins the workers (idempotent).
  void shutdown();
  /// Publishes the heartbeat now.
  void publish_status();

 private:
  void on_frame(const uvd::frame_t& frame, const bus::Received& where);
  void on_frame_embedding(const uvd::frame_embedding_t& embedding, const bus::Received& where);
  void on_control(const uvd::control_t& control, const bus::Received& where);
  void on_bot_core(const std::string& stream, const bot_core::image_t& image,
                   const bus::Received& where);
  void on_fault(const bus::Received& where, const std::string& what);
  void enqueue_frame(StreamProcessor& processor, uvd::frame_t frame, const bus::Received& where,
                     std::int64_t waited_ns, std::optional<GivenEmbedding> given = std::nullopt);
  // The processor of `stream` (created if new), or null: silently for a stream of another
  // daemon's share, after publishing why not for a bad or not allowed id, too many streams, or
  // over its message rate.
  StreamProcessor* processor_for(const std::string& stream, const ErrorContext& where);
  // processor_for() without the rate limit: the caller admits the input (admit()).
  StreamProcessor* stream_for(const std::string& stream, const ErrorContext& where);
  // The stream's message rate admits one more input; else publishes rate_limited: false.
  bool admit(StreamProcessor& processor, const ErrorContext& where);
  // True (counted as a late drop, nothing published) for a live frame that waited in the
  // socket buffer (`waited_ns`) past live-frame-deadline-ms: the backlog of a pause is dropped
  // before it counts against the rate limit.
  bool dropped_late(StreamProcessor& processor, std::int8_t role, std::int64_t waited_ns);
  // Logs the live frames each stream dropped past the deadline since the last heartbeat.
  void log_late_drops();
  // True if `stream` is in this daemon's share (--shard and --streams).
  bool serves(const std::string& stream) const;
  bool allowed(const std::string& stream) const;
  void publish_tasks();
  // Queues an END_DEMO for every demo idle for demo-idle-timeout.
  void close_idle_demos();
  // Forgets streams without input for stream-idle-timeout (unbound-stream-idle-timeout for
  // streams that never followed a task or began a demo) and no job queued or running.
  void evict_idle_streams();
  // With max-streams active: forgets the longest-idle stream that never followed a task or
  // began a demo and has no job, so that a new stream gets its slot. False if there is none.
  bool make_room(std::int64_t now);
  // Forgets one stream (its demo abandoned, its lane dropped) and logs why.
  void evict(std::map<std::string, std::unique_ptr<StreamProcessor>>::iterator it,
             const std::string& why);
  // GET_TASK: checks its ids (an error naming the field), then passes it to the library, which
  // answers with the stored task's final subgoal list or an error naming task_id.
  void request_task_subgoals(const uvd::control_t& control, const bus::Received& where);
  void worker_loop();

  Config config_;
  proto::Shard shard_;
  bool answers_library_;   // the one daemon of a fleet answering library commands and faults
  std::string daemon_id_;  // HOST:PID, in the heartbeat
  bus::Bus& bus_;
  encode::Encoder& encoder_;
  TaskStore& tasks_;
  Outputs outputs_;
  Library library_;  // after outputs_, which it publishes on
  ActiveDemos demos_;
  MemoryBudget memory_;  // measures queue_, declared later: asked only once running
  Services services_;
  WorkQueue queue_;
  std::map<std::string, std::unique_ptr<StreamProcessor>> streams_;  // LCM thread only
  std::vector<std::thread> workers_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_status_;
  std::int64_t streams_evicted_ = 0;
  bool shut_down_ = false;
  std::vector<bus::Subscription> subscriptions_;  // last: dropped before what handlers use
};

}  // namespace uvd::uvdd
