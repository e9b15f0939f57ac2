#pragma once
/// @file The channel names of one uvd deployment, all sharing one configurable prefix.

#include <cstddef>
#include <string>

namespace uvd::proto {

/// The channel prefix used by default.
inline constexpr const char* kDefaultPrefix = "UVD_";

/// The longest channel name LCM sends or subscribes to (LCM_MAX_CHANNEL_NAME_LENGTH): it
/// refuses longer ones, so a daemon on such channels hears nothing.
inline constexpr std::size_t kMaxChannelLength = 63;
/// The longest prefix: the longest channel, prefix + "FRAME_EMBEDDING", is then kMaxChannelLength.
inline constexpr std::size_t kMaxPrefixLength = kMaxChannelLength - 15;

/// Every channel of one deployment: uvdd's and the simulator's.
struct Channels {
  std::string frame;            ///< in: uvd.frame_t
  std::string frame_embedding;  ///< in: uvd.frame_embedding_t, instead of a frame
  std::string control;          ///< in: uvd.control_t
  std::string embedding;        ///< out: uvd.embedding_t, one per decoded frame
  std::string subgoals;         ///< out: uvd.subgoals_t, provisional, final and GET_TASK answers
  std::string goal;             ///< out: uvd.goal_t, one per live frame
  std::string status;           ///< out: uvd.status_t, 1 Hz
  std::string error;            ///< out: uvd.error_t, one per rejected input
  std::string tasks;            ///< out: uvd.task_list_t, on start, change and LIST_TASKS
  std::string following;        ///< out: uvd.following_t, one per accepted SET_TASK
  std::string observation;      ///< sim out: uvd.sim_observation_t, one per rollout control step
  std::string state;            ///< sim out: uvd.sim_state_t, privileged, one per control step
  std::string action;           ///< sim in: uvd.sim_action_t, one per observation, from the policy

  /// The channels for `prefix`.
  explicit Channels(const std::string& prefix = kDefaultPrefix)
      : frame(prefix + "FRAME"),
        frame_embedding(prefix + "FRAME_EMBEDDING"),
        control(prefix + "CONTROL"),
        embedding(prefix + "EMBEDDING"),
        subgoals(prefix + "SUBGOALS"),
        goal(prefix + "GOAL"),
        status(prefix + "STATUS"),
        error(prefix + "ERROR"),
        tasks(prefix + "TASKS"),
        following(prefix + "FOLLOWING"),
        observation(prefix + "SIM_OBS"),
        state(prefix + "SIM_STATE"),
        action(prefix + "SIM_ACTION") {}
};

}  // namespace uvd::proto
