#pragma once
/// @file Channel names of uvdd, all sharing one configurable prefix.

#include <string>

namespace uvd {

/// The LCM URL uvdd and its clients use by default (host-local, large receive buffer).
inline constexpr const char* kDefaultLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
/// The channel prefix used by default.
inline constexpr const char* kDefaultPrefix = "UVD_";

/// Every channel of one uvdd deployment.
struct Channels {
  std::string frame;      ///< in: uvd.frame_t
  std::string control;    ///< in: uvd.control_t
  std::string embedding;  ///< out: uvd.embedding_t, one per decoded frame
  std::string subgoals;   ///< out: uvd.subgoals_t, provisional and final
  std::string goal;       ///< out: uvd.goal_t, one per live frame
  std::string status;     ///< out: uvd.status_t, 1 Hz
  std::string error;      ///< out: uvd.error_t, one per rejected input
  std::string tasks;      ///< out: uvd.task_list_t, on start, change and LIST_TASKS

  /// The channels for `prefix`.
  explicit Channels(const std::string& prefix = kDefaultPrefix)
      : frame(prefix + "FRAME"),
        control(prefix + "CONTROL"),
        embedding(prefix + "EMBEDDING"),
        subgoals(prefix + "SUBGOALS"),
        goal(prefix + "GOAL"),
        status(prefix + "STATUS"),
        error(prefix + "ERROR"),
        tasks(prefix + "TASKS") {}
};

}  // namespace uvd
