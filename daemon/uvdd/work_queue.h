#pragma once
/// @file Bounded per-stream job queues served by a worker pool: each stream's jobs run in
/// order and on one worker at a time; streams share the workers fairly by the worker time
/// they used lately, so a stream of expensive frames cannot crowd out a cheap one.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "daemon/core/embeddings.h"
#include "uvd/control_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::uvdd {

class StreamProcessor;

/// A frame waiting to be decoded and embedded.
/// An embedding the sender computed (uvd.frame_embedding_t), checked on arrival.
struct GivenEmbedding {
  std::string encoder;  ///< The sender's encoder fingerprint.
  Embedding values;     ///< Finite values.
};

/// One frame to embed (or already embedded), with where it came from.
struct FrameJob {
  uvd::frame_t frame;        ///< The frame as received (bot_core images converted); no image
                             ///< when `given`.
  std::string channel;       ///< Channel it arrived on (for error messages).
  std::int64_t recv_ns = 0;  ///< Steady-clock receive time.
  std::int64_t arrival_wait_ns = 0;     ///< From its arrival on this host to its intake.
  std::optional<GivenEmbedding> given;  ///< Set for a frame_embedding_t: nothing to decode.
};

/// A control command, ordered with the stream's frames.
struct ControlJob {
  uvd::control_t control;    ///< The command.
  std::string channel;       ///< Channel it arrived on.
  bool idle_close = false;   ///< An END_DEMO the daemon made because the demo went idle.
  std::int64_t recv_ns = 0;  ///< When it arrived, bus::steady_ns() (0: made by the daemon).
};

/// One unit of work for a stream.
using Job = std::variant<FrameJob, ControlJob>;

/// Jobs of one stream.
struct Lane {
  StreamProcessor* processor = nullptr;  ///< Who runs the jobs.
  std::deque<Job> jobs;                  ///< Waiting, in arrival order.
  int live_frames = 0;                   ///< Live / embed-only frames among jobs.
  int demo_frames = 0;                   ///< Demo frames among jobs.
  std::int64_t bytes = 0;                ///< Bytes the jobs hold (job_bytes()).
  bool scheduled = false;                ///< In the ready list or being run.
  double usage_s = 0;                    ///< Worker seconds used, decaying (WorkQueue's clock).
  std::int64_t usage_ns = 0;             ///< When usage_s was last brought up to date.
  std::int64_t started_ns = 0;           ///< When the running job was taken.
};

/// What push() did with a job.
enum class PushResult {
  kQueued,               ///< Queued.
  kQueuedDroppedOldest,  ///< Queued; the oldest waiting live frame was dropped.
  kRejectedFull,         ///< Not queued: the stream's demo queue is full (frames).
  kRejectedBytes,        ///< Not queued: the stream's queue holds its byte capacity.
  kRejectedStopping,     ///< Not queued: the queue is shutting down.
};

/// Steady time in nanoseconds.
using Clock = std::function<std::int64_t()>;

/// The bytes a job holds while it waits: image data, a given embedding's values, the subgoal
/// images of a command.
std::int64_t job_bytes(const Job& job);

/// No bound (the default byte capacity and stop grace).
inline constexpr std::int64_t kUnbounded = std::numeric_limits<std::int64_t>::max();

/// The queues of every stream plus the ready list the workers take from.
///
/// Fair share: each lane's worker time decays with a 0.25 s time constant. A worker takes the
/// ready lane that used least lately. The last idle worker is not given to a lane while another
/// stream active in the last 2 s used less and is waiting for its next frame: it stays free for
/// that stream, so a cheap stream keeps its rate while expensive ones saturate the others.
class WorkQueue {
 public:
  /// At most `live_capacity` live and `demo_capacity` demo frames, and `byte_capacity` bytes of
  /// jobs, wait per stream; `workers` threads take jobs; `clock` gives the time (steady_clock by
  /// default).
  WorkQueue(int live_capacity, int demo_capacity, int workers = 1, Clock clock = {},
            std::int64_t byte_capacity = kUnbounded);

  /// Adds a job to `lane`. A live frame over either capacity replaces the oldest waiting live
  /// frames (newest wins) and is refused (kRejectedBytes) only if those do not make room; a demo
  /// frame over either is refused; controls are never refused before stop() (their bytes count).
  PushResult push(Lane& lane, Job job);
  /// Blocks for the next job; false once stopped and every lane is empty.
  bool take(Lane*& lane, Job& job);
  /// The next job if the fair-share rule lets one run now (never blocks).
  bool try_take(Lane*& lane, Job& job);
  /// Called by the worker after running a job taken from `lane`.
  void finished(Lane& lane);
  /// Forgets an idle lane that is about to be destroyed.
  void forget(Lane& lane);
  /// Refuses new jobs; workers drain what is queued for up to `grace_ns`, then the jobs still
  /// waiting are discarded (counted in discarded()) and take() returns false once the running
  /// ones finished.
  void stop(std::int64_t grace_ns = kUnbounded);
  /// Jobs discarded because the stop's grace ran out: all of them, and the demo frames among
  /// them.
  std::pair<std::int64_t, std::int64_t> discarded() const;
  /// Jobs waiting in `lane`.
  int depth(const Lane& lane) const;
  /// Bytes of the jobs waiting in every lane (job_bytes()); never waits for the queue's lock.
  std::int64_t bytes() const { return bytes_.load(std::memory_order_relaxed); }
  /// True if `lane` has no job waiting or running (only the pushing thread can change that).
  bool idle(const Lane& lane) const;

 private:
  // Brings lane.usage_s up to `now` (decay).
  void decay(Lane& lane, std::int64_t now) const;
  // The lane to run now, removed from ready_, or null (nothing ready, or the last worker is
  // kept for a stream that used less).
  Lane* choose(std::int64_t now);
  bool take_locked(Lane*& lane, Job& job);
  // Past the stop's grace: empties every ready lane (and `also`, a lane just run), counting.
  void discard_if_late(std::int64_t now, Lane* also = nullptr);
  void discard(Lane& lane);

  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::deque<Lane*> ready_;
  std::map<Lane*, std::int64_t> active_;  // lane -> its last push, within 2 s
  int live_capacity_;
  int demo_capacity_;
  std::int64_t byte_capacity_;
  int workers_;
  Clock clock_;
  int running_ = 0;  // jobs taken and not yet finished
  bool stopping_ = false;
  std::int64_t discard_at_ns_ = kUnbounded;  // after stop(): when the grace ends
  std::int64_t discarded_ = 0;
  std::int64_t discarded_demo_ = 0;
  std::atomic<std::int64_t> bytes_{0};  // the sum of every lane's bytes, for bytes()
};

}  // namespace uvd::uvdd
