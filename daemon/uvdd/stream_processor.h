#pragma once
/// @file Everything uvdd does for one stream: decode, embed, record demos, follow tasks.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "daemon/core/goal_relay.h"
#include "daemon/core/reward.h"
#include "daemon/encode/encoder.h"
#include "daemon/uvdd/demo_recorder.h"
#include "daemon/uvdd/latency_stats.h"
#include "daemon/uvdd/live_follower.h"
#include "daemon/uvdd/memory_budget.h"
#include "daemon/uvdd/outputs.h"
#include "daemon/uvdd/task_store.h"
#include "daemon/uvdd/token_bucket.h"
#include "daemon/uvdd/work_queue.h"
#include "proto_lcm/image_decode.h"
#include "uvd/stream_status_t.hpp"

namespace uvd::uvdd {

/// Demo episode ids being recorded on any stream (one stream per id at a time). Thread-safe.
class ActiveDemos {
 public:
  /// Claims `episode`; false if another stream records it.
  bool claim(const std::string& episode);
  /// Releases `episode`.
  void release(const std::string& episode);
  /// Adds `delta` to the bytes the demos being recorded or ended hold (for MemoryBudget).
  void add_bytes(std::int64_t delta) { bytes_ += delta; }
  /// The bytes the demos being recorded or ended hold; never waits for a lock.
  std::int64_t bytes() const { return bytes_.load(std::memory_order_relaxed); }

 private:
  std::mutex mutex_;
  std::set<std::string> episodes_;
  std::atomic<std::int64_t> bytes_{0};
};

/// What every stream shares.
struct Services {
  encode::Encoder& encoder;                               ///< The frozen encoder.
  proto::DecodeLimits limits;                             ///< Decoder caps.
  std::map<std::string, std::int64_t> stream_max_pixels;  ///< Per-stream pixel caps.
  TaskStore& tasks;                                       ///< The task library.
  Outputs& outputs;                                       ///< Publishing.
  ActiveDemos& demos;                                     ///< Demo ids in progress.
  const MemoryBudget& memory;                             ///< Admission of new demos.
  DecomposeParams decompose;                              ///< Decomposition parameters.
  RelayParams relay;                ///< Relay parameters (mode is per stream).
  RewardParams reward;              ///< Reward parameters (mode is per stream).
  std::int8_t default_goal_mode;    ///< control_t::GOAL_MODE_* used for GOAL_MODE_DEFAULT.
  std::int8_t default_reward_mode;  ///< control_t::REWARD_MODE_* used for REWARD_MODE_DEFAULT.
  double provisional_interval_s;    ///< Seconds between provisional lists (0 = off).
  int thumbnail_size;               ///< Longer side of thumbnails.
  int max_demo_frames;              ///< Longest demo, frames.
  double max_missing_fraction;      ///< Above it a finished demo is refused.
  double demo_idle_timeout_s;       ///< An open demo idle this long is closed.
  std::int64_t live_deadline_ns;    ///< Live frames older than this are dropped (0 = never).
  bool announce_tasks;              ///< Publish the task list when a demo is stored.
};

/// One stream: its queue lane, counters and state. run() is called by one worker at a time;
/// the counters, status() and count_dropped_demo() may be called from any thread and never wait
/// for a job's slow work.
class StreamProcessor {
 public:
  /// The processor of stream `stream`.
  StreamProcessor(std::string stream, Services& services);

  /// Runs one job (a frame or a control command). Never throws.
  void run(Job& job) noexcept;

  /// Some input for this stream arrived at steady time `now_ns` (it is not idle). False if the
  /// stream sent more than `rate` messages per second (1 s burst): drop the input.
  bool admit(std::int64_t now_ns, double rate) {
    last_input_ns_ = now_ns;
    return admission_.take(rate, rate, now_ns);
  }
  /// Some input arrived at `now_ns` that is not subject to the rate limit (a live frame
  /// dropped as late on arrival).
  void note_input(std::int64_t now_ns) { last_input_ns_ = now_ns; }
  /// True if a live frame this old (ns) is past live-frame-deadline-ms.
  bool past_deadline(std::int64_t age_ns) const {
    return services_.live_deadline_ns > 0 && age_ns > services_.live_deadline_ns;
  }
  /// A live frame was dropped, `age_ns` old, past live-frame-deadline-ms: counted in dropped and
  /// in the late drops the heartbeat logs. Any thread.
  void count_late_live(std::int64_t age_ns);
  /// The late drops since the last call and the oldest of them (ns): the heartbeat logs them.
  std::pair<std::int64_t, std::int64_t> take_late_drops();
  /// Nanoseconds since the last input, at steady time `now_ns`.
  std::int64_t idle_ns(std::int64_t now_ns) const { return now_ns - last_input_ns_; }
  /// Whether the stream ever followed a task or began a demo (else it only sent frames or was
  /// refused: the first to make room). Any thread.
  bool bound() const { return bound_.load(std::memory_order_relaxed); }
  /// The episode of the open demo if it has been idle for demo_idle_timeout_s at `now_ns` and
  /// was not returned before (the caller queues its idle close); else nullopt.
  std::optional<std::string> demo_to_close(std::int64_t now_ns);
  /// The frame was received (before queueing).
  void count_received() { ++received_; }
  /// A live frame was dropped because a newer one arrived.
  void count_dropped_live() { ++dropped_; }
  /// A demo frame was refused because the demo queue is full: counted and recorded missing.
  void count_dropped_demo(const std::string& episode, int frame_index);
  /// An input was rejected before queueing (its error is already published).
  void count_rejected() { ++rejected_; }
  /// What the next frame of a stream without its own numbering (bot_core images) is: a demo
  /// frame 0, 1, ... of the demo begun on the control channel, else a live frame. Bus thread.
  struct AutoFrame {
    std::int8_t role;     ///< frame_t::ROLE_DEMO or ROLE_LIVE.
    std::string episode;  ///< The demo's episode, empty for live frames.
    int index;            ///< The frame index.
  };
  AutoFrame next_auto_frame();
  /// True if the next auto-numbered frame is a demo frame. Bus thread.
  bool recording_auto_demo() const { return auto_demo_.has_value(); }
  /// A control command for this stream arrived (bus thread): BEGIN_DEMO, END_DEMO and RESET
  /// steer next_auto_frame(); an END_DEMO without num_frames (-1) after auto-numbered demo
  /// frames gets their count, so that frames lost at the end are reported.
  void on_control_received(uvd::control_t& control);

  /// The counters for the heartbeat; `period_s` is the time since the previous call.
  uvd::stream_status_t status(int queue_depth, double period_s);
  /// The queue lane of this stream.
  Lane& lane() { return lane_; }
  /// The stream id.
  const std::string& stream() const { return stream_; }
  /// Called on shutdown: reports an unfinished demo (never stored, never announced).
  void abandon_demo(const std::string& why);

 private:
  void run_frame(FrameJob& job);
  // True (counted) if a live frame is past live-frame-deadline-ms now.
  bool dropped_stale(const FrameJob& job);
  void run_control(const ControlJob& job);
  void begin_demo(const ControlJob& job);
  /// Reports BEGIN_DEMO's refusal and keeps it for the demo's frames and END_DEMO.
  void refuse_demo(const ErrorContext& where, ErrorCode code, const std::string& text);
  /// The frame or END_DEMO of `episode` finds no demo: reports the refusal of its BEGIN_DEMO if
  /// it was refused (true), else nothing (false).
  bool report_refused_demo(const ErrorContext& where, const std::string& episode);
  void end_demo(const ControlJob& job);
  void set_task(const ControlJob& job);
  // The parts of set_task(); each reports its own error and returns false on one.
  /// SET_TASK's episode (empty or a task id) and task_id (empty for inline images, else a task
  /// id) are acceptable; else reports bad_task_id.
  bool ids_acceptable(const uvd::control_t& c, const ErrorContext& where);
  bool resolve_modes(const uvd::control_t& c, const ErrorContext& where, FollowSpec& spec);
  bool resolve_stored_task(const uvd::control_t& c, const ErrorContext& where, FollowSpec& spec);
  bool encode_inline_subgoals(const uvd::control_t& c, const ErrorContext& where, FollowSpec& spec);
  // `rgb` is empty and `encoder` the sender's for a frame_embedding_t.
  void on_demo_frame(const FrameJob& job, const cv::Mat& rgb, const Embedding& embedding,
                     const std::string& encoder);
  void on_live_frame(const FrameJob& job, const Embedding& embedding, const std::string& encoder);
  void publish_provisional(std::int64_t now_ns);
  // Marks the frames the bus thread refused (count_dropped_demo) missing in the demo being
  // recorded, if they are its frames.
  void take_dropped_demo_frames();
  // Sets (or clears) the demo the bus thread sees as open.
  void set_open_demo(std::optional<std::string> episode);
  // Publishes a demo's final list and notes when (repeats received before that are answered).
  void publish_final_list(const uvd::subgoals_t& list);
  // Publishes the stored task's list again for a repeated END_DEMO of the demo this stream
  // stored last; false if it is not that.
  bool repeat_stored_demo(const ControlJob& job);
  void error(const ErrorContext& where, ErrorCode code, const std::string& text);
  // Counts `bytes` as what this stream's demo holds (in services_.demos, for MemoryBudget).
  void count_demo_bytes(std::int64_t bytes);

  std::string stream_;
  Services& services_;
  proto::DecodeLimits limits_;  // the services' with this stream's pixel cap
  Lane lane_;
  LatencyStats latency_;

  std::atomic<std::int64_t> received_{0};
  std::atomic<std::int64_t> decoded_{0};
  std::atomic<std::int64_t> rejected_{0};
  std::atomic<std::int64_t> no_task_frames_{0};
  std::atomic<std::int64_t> dropped_{0};
  std::int64_t decoded_at_last_status_ = 0;
  std::optional<std::string> auto_demo_;  // bus thread: the demo auto frames belong to
  int auto_demo_index_ = 0;
  int auto_live_index_ = 0;
  std::atomic<std::int64_t> last_input_ns_;
  std::atomic<bool> bound_{false};               // set by a worker: followed a task or began a demo
  TokenBucket admission_;                        // bus thread only
  std::atomic<std::int64_t> late_dropped_{0};    // since the last take_late_drops()
  std::atomic<std::int64_t> oldest_late_ns_{0};  // the oldest of them

  // Worker state: used only by run() (one worker at a time per stream) and by abandon_demo()
  // once the workers have stopped, so the slow work on it (decomposing, storing, publishing)
  // holds no lock.
  std::optional<DemoRecorder> demo_;
  std::int64_t demo_bytes_ = 0;  // what this stream counts in services_.demos (set after each job)
  std::optional<LiveFollower> follower_;
  std::int64_t last_provisional_ns_ = 0;
  std::string last_stored_demo_;  // the demo this stream stored last, until its next BEGIN_DEMO
  // The BEGIN_DEMO refused last on this stream, until the next BEGIN_DEMO or RESET: its frames
  // and END_DEMO get that refusal again, not a no_demo that says to send BEGIN_DEMO.
  struct RefusedDemo {
    std::string episode;
    ErrorCode code;
    std::string text;
  };
  std::optional<RefusedDemo> refused_demo_;
  std::int64_t last_list_published_ns_ = 0;  // when its final list was last published

  // Shared with the bus thread (status(), count_dropped_demo()). Held only to copy or assign
  // these fields, never across slow work, so intake and the heartbeat never wait for a demo.
  std::mutex state_mutex_;
  std::map<std::string, std::vector<int>> dropped_demo_frames_;  // by episode, not yet applied
  std::int8_t role_ = 0;
  std::string episode_;
  std::string task_id_;
  std::optional<std::string> open_demo_;  // the demo being recorded, if any
  bool idle_close_queued_ = false;        // demo_to_close() returned open_demo_
  int goal_index_ = -1;                   // -1 until a task is followed
  int num_goals_ = 0;
  double normalized_distance_ = 0;
  double reward_ = 0;
};

}  // namespace uvd::uvdd
