#pragma once
/// @file The uvd client library: what a robot stack, simulator or policy links to send frames
/// to uvdd and receive embeddings, subgoals, goals and rewards over LCM.
///
/// Typical live loop:
///   uvd::client::Client client;                       // default LCM URL and prefix
///   client.follow_task("cam0", "pick-place-1");       // a task recorded earlier
///   for (int t = 0;; ++t) {
///     client.send_frame("cam0", "rollout-7", t, uvd::client::Role::kLive, rgb);
///     uvd::goal_t goal = client.wait_goal("cam0", "rollout-7", t);
///     // goal.next_goal_index, goal.reward.total, goal.done ...
///   }

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

// An installed header: it includes the others by their public names (clients/lib/CMakeLists.txt).
#include "uvd/control_t.hpp"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/image_data_t.hpp"
#include "uvd/proto/channels.h"
#include "uvd/proto/lcm_url.h"
#include "uvd/status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"

namespace uvd::bus {
class Bus;
class Subscription;
}  // namespace uvd::bus

namespace uvd::client {

/// What a frame is for.
enum class Role : std::int8_t {
  kDemo = uvd::frame_t::ROLE_DEMO,             ///< Part of a demo (between begin/end_demo).
  kLive = uvd::frame_t::ROLE_LIVE,             ///< Run-time observation: goal + reward back.
  kEmbedOnly = uvd::frame_t::ROLE_EMBED_ONLY,  ///< Only embedded.
};

/// How frames are encoded on the wire.
enum class Encoding : std::int8_t {
  kJpeg = uvd::image_data_t::ENCODING_JPEG,  ///< JPEG (quality 90); the usual choice.
  kPng = uvd::image_data_t::ENCODING_PNG,    ///< PNG, lossless.
  kRgb8 = uvd::image_data_t::ENCODING_RGB8,  ///< Raw RGB rows.
};

/// How a live stream picks its goal.
enum class GoalMode : std::int8_t {
  kDefault = uvd::control_t::GOAL_MODE_DEFAULT,    ///< The daemon's --goal-mode.
  kBudgeted = uvd::control_t::GOAL_MODE_BUDGETED,  ///< Relay with subgoal budgets.
  kDistance = uvd::control_t::GOAL_MODE_DISTANCE,  ///< Relay on distance alone.
  kNearest = uvd::control_t::GOAL_MODE_NEAREST,    ///< Subgoal of the nearest demo frame.
};

/// Which reward a live stream gets.
enum class RewardMode : std::int8_t {
  kDefault = uvd::control_t::REWARD_MODE_DEFAULT,       ///< The daemon's --reward-mode.
  kUvd = uvd::control_t::REWARD_MODE_UVD,               ///< UVD reward (Eq. 8).
  kFinalGoal = uvd::control_t::REWARD_MODE_FINAL_GOAL,  ///< Final-goal baseline.
};

/// Where to find the daemon.
struct ClientOptions {
  std::string lcm_url = proto::default_lcm_url();  ///< LCM URL (keep ttl=0 on one host).
  std::string prefix = proto::kDefaultPrefix;      ///< uvdd's --prefix.
};

/// uvdd rejected something this client sent (the error_t is attached), or a wait timed out.
struct ClientError : std::runtime_error {
  /// `error` is empty for timeouts.
  ClientError(const std::string& what, std::optional<uvd::error_t> error)
      : std::runtime_error(what), error(std::move(error)) {}
  std::optional<uvd::error_t> error;  ///< The daemon's error message, if that was the cause.
};

/// A connection to uvdd. Not thread-safe: use it from one thread (callbacks run inside
/// handle() and the wait_* calls, on that thread).
class Client {
 public:
  /// Opens its own LCM connection. Throws std::runtime_error if LCM cannot start.
  explicit Client(const ClientOptions& options = {});
  /// Uses an existing bus (e.g. one "memq://" bus shared with an in-process daemon).
  explicit Client(bus::Bus& bus, const std::string& prefix = proto::kDefaultPrefix);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Sending.

  /// Starts recording demo `episode` on `stream`; the episode id becomes the task id. uvdd does
  /// not confirm it: if it was lost, the demo's frames get no_demo errors, and it is worth
  /// sending again once a frame sent after it gets one (uvd stream does; the frames before the
  /// repeat are then missing). A repeat while the demo is open is refused with demo_active,
  /// which ends finish_demo() and wait_final_subgoals().
  void begin_demo(const std::string& stream, const std::string& episode);
  /// Ends the demo; `num_frames` is how many frames were sent (-1 if unknown).
  void end_demo(const std::string& stream, const std::string& episode, int num_frames);
  /// Sends one RGB (CV_8UC3) frame; `utime` 0 means now. Returns the utime sent.
  std::int64_t send_frame(const std::string& stream, const std::string& episode, int frame_index,
                          Role role, const cv::Mat& rgb, Encoding encoding = Encoding::kJpeg,
                          std::int64_t utime = 0);
  /// Sends an already-encoded frame as is; throws std::invalid_argument if image.size differs
  /// from the number of data bytes or the message would exceed proto::kMaxMessageBytes (it
  /// would vanish on the way: encode it smaller, e.g. as JPEG).
  void send_frame(const uvd::frame_t& frame);
  /// Sends the embedding of one frame, computed by the caller's own encoder, instead of the
  /// frame (uvd.frame_embedding_t): uvdd treats it as it would the embedding of a frame it
  /// decoded. `encoder` is the encoder's fingerprint (a stream, a demo and a task never mix
  /// two), `encoder_name` a name for people; `utime` 0 means now. Returns the utime sent.
  std::int64_t send_embedding(const std::string& stream, const std::string& episode,
                              int frame_index, Role role, const std::string& encoder,
                              const std::vector<float>& values,
                              const std::string& encoder_name = "", std::int64_t utime = 0);
  /// Makes `stream` follow stored task `task_id` and waits for uvdd to confirm it, sending
  /// SET_TASK again every `resend_every` while neither the confirmation (following_t) nor a
  /// refusal arrived. Returns the confirmation. Throws ClientError with uvdd's error if it
  /// refused (unknown_task, bad_task_id, bad_field, bad_stream, too_many_streams): the stream
  /// then follows no task, its live frames get no_task, and this client accepts no goal of it
  /// until a later SET_TASK is confirmed. Throws ClientError if nothing arrived within
  /// `timeout`. From the confirmation on, wait_goal() and on_goal() see only goals of `task_id`
  /// for this stream (see wait_goal()).
  uvd::following_t follow_task(const std::string& stream, const std::string& task_id,
                               GoalMode goal_mode = GoalMode::kDefault,
                               RewardMode reward_mode = RewardMode::kDefault,
                               std::chrono::milliseconds timeout = std::chrono::seconds(5),
                               std::chrono::milliseconds resend_every = std::chrono::seconds(1));
  /// Makes `stream` follow the given subgoal images (distance relay; no budgets), confirmed as
  /// follow_task() is (a refusal: an image that does not decode, bad_field).
  uvd::following_t follow_images(const std::string& stream,
                                 const std::vector<cv::Mat>& rgb_subgoals,
                                 RewardMode reward_mode = RewardMode::kDefault,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(5),
                                 std::chrono::milliseconds resend_every = std::chrono::seconds(1));
  /// Restarts the relay and rewards of `stream` and discards a demo being recorded on it.
  void reset(const std::string& stream);
  /// Deletes a stored task.
  void delete_task(const std::string& task_id);
  /// Asks the daemon to publish its task list.
  void request_tasks();
  /// Asks the daemon to publish stored task `task_id`'s final subgoal list (GET_TASK); the
  /// answer arrives on the subgoals channel with episode == task_id.
  void request_task_subgoals(const std::string& task_id);

  // Receiving: callbacks (replace any earlier one of the same kind).

  /// Every goal_t (one per live frame of any stream), except, for a stream this client made
  /// follow a task (follow_task(), follow_images()), goals of any other task.
  void on_goal(std::function<void(const uvd::goal_t&)> callback);
  /// Every subgoals_t (provisional and final), once all its pages arrived: the list whole, as
  /// one message (page 0 of num_pages 1).
  void on_subgoals(std::function<void(const uvd::subgoals_t&)> callback);
  /// Every error_t.
  void on_error(std::function<void(const uvd::error_t&)> callback);
  /// Every status_t heartbeat.
  void on_status(std::function<void(const uvd::status_t&)> callback);
  /// Every task_list_t, joined from its pages.
  void on_tasks(std::function<void(const uvd::task_list_t&)> callback);
  /// Every embedding_t (subscribes to the embedding channel on first use).
  void on_embedding(std::function<void(const uvd::embedding_t&)> callback);

  /// Dispatches incoming messages for up to `timeout_ms`; returns how many were handled.
  int handle(int timeout_ms);

  // Blocking helpers: they pump handle() until the answer arrives.

  /// The goal of one live frame. Throws ClientError if the daemon rejected that frame, if
  /// the stream is one this client made follow a task and the goal is of another task (another
  /// process sent SET_TASK for it, or it follows none after a refusal), or if nothing arrived
  /// within `timeout`.
  uvd::goal_t wait_goal(const std::string& stream, const std::string& episode, int frame_index,
                        std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// The final subgoal list of a demo (after end_demo); check `stored` before following it.
  /// Throws ClientError if the daemon refused the demo (bad or existing id, empty demo,
  /// discarded) or nothing arrived within `timeout`.
  uvd::subgoals_t wait_final_subgoals(const std::string& stream, const std::string& episode,
                                      std::chrono::milliseconds timeout = std::chrono::seconds(30));
  /// Ends the demo (END_DEMO) and waits for its final subgoal list, sending END_DEMO again
  /// every `resend_every` until the list or a refusal arrives: on a lossy network END_DEMO or
  /// its answer may be lost, and uvdd answers a repeated END_DEMO of a demo it stored with the
  /// stored task's final list. Prefer it to end_demo() + wait_final_subgoals(), which give up
  /// when one message is lost. Throws ClientError as wait_final_subgoals() does; a refused demo
  /// (demo_incomplete) whose list was lost is not kept, so a repeat then gets no_demo, and the
  /// error names the refusal if it arrived.
  uvd::subgoals_t finish_demo(const std::string& stream, const std::string& episode, int num_frames,
                              std::chrono::milliseconds timeout = std::chrono::seconds(30),
                              std::chrono::milliseconds resend_every = std::chrono::seconds(1));
  /// The subgoals of stored task `task_id` (sends GET_TASK): what its demo's final list had
  /// (subgoals, subgoal_frames, budgets, embeddings, thumbnails, missing frames), with
  /// is_final and stored true. Works for any task the daemon stored, also one recorded before
  /// this client or the daemon started. Sends GET_TASK again every `resend_every` until the
  /// list is complete: a long list comes in pages, and pages lost on the way are made up by
  /// the next answer. Throws ClientError if the daemon refused the id (unknown_task,
  /// bad_task_id) or nothing arrived within `timeout`.
  uvd::subgoals_t fetch_task_subgoals(
      const std::string& task_id, std::chrono::milliseconds timeout = std::chrono::seconds(5),
      std::chrono::milliseconds resend_every = std::chrono::seconds(1));
  /// The task library (sends LIST_TASKS): sends it again every `resend_every` until a whole
  /// list arrives, as a lost request or a lost page would otherwise cost the answer. Throws
  /// ClientError if nothing arrived within `timeout`.
  uvd::task_list_t fetch_tasks(std::chrono::milliseconds timeout = std::chrono::seconds(5),
                               std::chrono::milliseconds resend_every = std::chrono::seconds(1));
  /// The next task list (call request_tasks() first). Throws ClientError on timeout.
  uvd::task_list_t wait_tasks(std::chrono::milliseconds timeout = std::chrono::seconds(5));
  /// The next status heartbeat. Throws ClientError on timeout.
  uvd::status_t wait_status(std::chrono::milliseconds timeout = std::chrono::seconds(3));

  /// The channel names in use.
  const proto::Channels& channels() const { return channels_; }

 private:
  struct Inbox;
  void subscribe_outputs();
  std::int64_t send_control(uvd::control_t control);
  uvd::following_t set_task(const uvd::control_t& command, std::chrono::milliseconds timeout,
                            std::chrono::milliseconds resend_every);
  template <typename Predicate>
  void pump_until(Predicate done, std::chrono::milliseconds timeout, const std::string& what);
  // pump_until(done), calling send() first and again every `resend_every` until done().
  template <typename Predicate>
  void pump_resending(Predicate done, const std::function<void()>& send,
                      std::chrono::milliseconds timeout, std::chrono::milliseconds resend_every,
                      const std::string& what);
  uvd::subgoals_t await_final_subgoals(const std::string& stream, const std::string& episode,
                                       std::chrono::milliseconds timeout,
                                       const std::function<void()>& on_tick);

  std::unique_ptr<bus::Bus> owned_bus_;
  bus::Bus& bus_;
  proto::Channels channels_;
  std::unique_ptr<Inbox> inbox_;
  bool embedding_subscribed_ = false;
  std::vector<bus::Subscription> subscriptions_;  // last: dropped before the inbox they feed
};

}  // namespace uvd::client
