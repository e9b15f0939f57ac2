#pragma once
/// @file What `uvd view` shows, kept bounded: per stream only its latest frame, goal and
/// status, a curve of at most `history` points; the subgoal lists of at most `max_tasks` tasks,
/// the last `max_errors` errors. The bus thread writes it, the HTTP threads read copies of it:
/// every method holds one mutex only to copy a few values or swap a pointer, so a slow browser
/// never holds up the bus reading.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clients/lib/uvd_client.h"

namespace uvd::cli {

/// The bounds of a ViewState.
struct ViewLimits {
  int history = 300;     ///< curve points kept per stream
  int max_streams = 64;  ///< streams kept (the one heard from least recently goes first)
  int max_tasks = 64;    ///< subgoal lists kept (likewise)
  int max_errors = 50;   ///< latest errors kept
};

/// One point of a stream's curves: one goal_t.
struct CurvePoint {
  int frame_index = 0;
  double distance = 0;
  double normalized_distance = 0;
  double reward = 0;
};

/// An image as it came over the bus, shared between the state and the HTTP threads.
using SharedImage = std::shared_ptr<const uvd::image_data_t>;

class ViewState {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ViewState(ViewLimits limits);

  // The bus thread.

  /// A camera frame: it becomes the stream's latest.
  void add_frame(const uvd::frame_t& frame);
  /// A goal: the stream's latest goal and one more point of its curves (a new episode starts
  /// the curves again).
  void add_goal(const uvd::goal_t& goal);
  /// A heartbeat: the daemon's status and its streams' counters.
  void add_status(const uvd::status_t& status);
  /// An error of uvdd.
  void add_error(const uvd::error_t& error);
  /// A subgoal list (provisional, final, or a GET_TASK answer): the list of task `episode`.
  void add_subgoals(const uvd::subgoals_t& subgoals);
  /// A message the viewer could not decode (shown among the errors).
  void add_fault(const std::string& channel, const std::string& what);

  /// Tasks some stream follows whose subgoal list the viewer has not got yet (ask uvdd).
  std::vector<std::string> missing_tasks() const;

  // The HTTP threads.

  /// Everything but the images, as JSON (see docs/operations.md#a-live-view-in-the-browser).
  nlohmann::json snapshot() const;
  /// The latest frame of `stream`; null if none.
  SharedImage frame(const std::string& stream) const;
  /// Thumbnail `index` of task `task_id`'s subgoal list; null if none.
  SharedImage thumbnail(const std::string& task_id, int index) const;

 private:
  struct Stream {
    // The latest frame.
    SharedImage frame;
    std::int64_t frame_seq = 0;  // frames seen on this stream
    int frame_index = -1;
    std::string frame_episode;
    std::int8_t frame_role = 0;
    // The latest goal and the curves of its episode.
    std::optional<uvd::goal_t> goal;
    std::deque<CurvePoint> curve;
    std::int64_t goals = 0;
    // The latest heartbeat's counters of it.
    std::optional<uvd::stream_status_t> status;
    std::string daemon_id;
    Clock::time_point heard;
  };
  struct Task {
    bool is_final = false;
    int num_frames = 0;
    std::vector<int> subgoal_frames;
    std::vector<SharedImage> thumbnails;
    Clock::time_point heard;
  };
  struct Daemon {
    uvd::status_t status;  // without its streams (they are in streams_)
    Clock::time_point heard;
  };

  Stream& stream_slot(const std::string& id);  // creates it; forgets the stalest beyond the cap
  static std::string followed_task(const Stream& s);

  const ViewLimits limits_;
  mutable std::mutex mutex_;
  std::map<std::string, Stream> streams_;
  std::map<std::string, Task> tasks_;
  std::map<std::string, Daemon> daemons_;
  std::deque<nlohmann::json> errors_;
  std::int64_t errors_seen_ = 0;
  std::int64_t frames_seen_ = 0;
  std::int64_t goals_seen_ = 0;
  std::int64_t heartbeats_seen_ = 0;
  std::int64_t streams_forgotten_ = 0;
};

}  // namespace uvd::cli
