#pragma once
/// @file Everything uvdd publishes, on the channels of its prefix.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "daemon/bus/bus.h"
#include "daemon/uvdd/error_limiter.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/lcm_url.h"
#include "uvd/embedding_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"

namespace uvd::uvdd {

/// The codes of error_t, as uvdd reports them.
using ErrorCode = proto::ErrorCode;

/// Where an error belongs.
struct ErrorContext {
  std::string stream;    ///< Stream id (may be empty).
  std::string episode;   ///< Episode id (may be empty).
  int frame_index = -1;  ///< Frame index, -1 if not a frame.
  std::string channel;   ///< Channel the input arrived on.
};

/// How much Outputs publishes.
struct OutputLimits {
  ErrorRateLimit errors;                                       ///< Errors per stream and code.
  std::map<proto::ErrorCode, ErrorRateLimit> errors_per_code;  ///< Codes limited otherwise.
  std::optional<ErrorRateLimit> errors_total;                  ///< All errors together.
  std::size_t max_page_bytes = proto::kMaxMessageBytes;        ///< Largest list page.
};

/// Publishes uvdd's output messages. Publishing never throws: a transport failure is logged.
/// Thread-safe.
class Outputs {
 public:
  /// Publishes on `bus` with the channel names of `channels`, within `limits`: errors per
  /// stream and code, and subgoal and task lists in pages.
  Outputs(bus::Bus& bus, proto::Channels channels, OutputLimits limits = {});

  /// One rejected input: logs it and publishes an error_t whose code is wire_name(code), unless
  /// the stream had too many errors of that code lately (then it is only counted; the next one
  /// published says how many were suppressed).
  void error(const ErrorContext& where, ErrorCode code, const std::string& text);
  /// An embedding.
  void embedding(const uvd::embedding_t& message);
  /// A provisional or final subgoal list (num_* matching its arrays), in pages.
  void subgoals(const uvd::subgoals_t& message);
  /// One page of a subgoal list, as it is (proto::split_pages made it).
  void subgoals_page(const uvd::subgoals_t& page);
  /// The goal and reward of a live frame.
  void goal(const uvd::goal_t& message);
  /// The heartbeat.
  void status(const uvd::status_t& message);
  /// The task library, in pages.
  void tasks(const uvd::task_list_t& message);
  /// One page of the task library, as it is.
  void tasks_page(const uvd::task_list_t& page);
  /// The acknowledgement of an accepted SET_TASK.
  void following(const uvd::following_t& message);

  /// Error messages published so far.
  std::int64_t errors() const { return errors_.load(); }
  /// Errors suppressed by the rate limit so far.
  std::int64_t errors_suppressed() const { return limiter_.suppressed(); }
  /// The channel names.
  const proto::Channels& channels() const { return channels_; }

 private:
  template <typename Message>
  void send(const std::string& channel, const Message& message);

  bus::Bus& bus_;
  proto::Channels channels_;
  std::size_t max_page_bytes_;
  std::atomic<std::int64_t> errors_{0};
  ErrorLimiter limiter_;
};

}  // namespace uvd::uvdd
