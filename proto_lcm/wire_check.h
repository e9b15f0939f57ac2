#pragma once
/// @file Checks of a message's raw bytes before lcm-gen decodes them. The generated decode()
/// allocates whatever an array's length field declares before it reads the elements, so a small
/// message declaring 2^31 elements costs gigabytes; these checks walk the encoding and compare
/// every declared count with the bytes that actually follow, without allocating. There is one
/// for every message type, uvdd's inputs and its outputs alike: the bus runs the type's check
/// (WireCheckOf) before every decode, in uvdd and in every client.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

// The generated message types (uvd/*.hpp, bot_core/*.hpp).
namespace uvd {
class control_t;
class embedding_t;
class error_t;
class following_t;
class frame_embedding_t;
class frame_t;
class goal_t;
class sim_action_t;
class sim_observation_t;
class sim_state_t;
class status_t;
class subgoals_t;
class task_list_t;
class task_t;
}  // namespace uvd
namespace bot_core {
class image_t;
}  // namespace bot_core

namespace uvd::proto {

/// What is wrong with the encoding of a message: the field and the reason, or nullopt if every
/// declared length fits the bytes received (decode() still checks the rest).
using WireProblem = std::optional<std::string>;

/// uvd.frame_t (image.size).
WireProblem frame_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.frame_embedding_t (dim; no bytes after its values: their count must equal dim).
WireProblem frame_embedding_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.control_t (num_subgoal_images, subgoal_images[k].size).
WireProblem control_wire_problem(const std::uint8_t* data, std::size_t size);
/// bot_core.image_t (size, nmetadata, metadata[k].n).
WireProblem bot_core_image_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.task_t, a task file (id, encoder, num_frames, dim, num_subgoals, thumbnails[k].size,
/// num_missing).
WireProblem task_wire_problem(const std::uint8_t* data, std::size_t size);

// uvdd's outputs, which the clients decode.
/// uvd.status_t (daemon_id, stream_patterns, encoder, num_streams, each stream's strings).
WireProblem status_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.subgoals_t (stream, episode, encoder, num_subgoals, dim, thumbnails[k].size,
/// num_missing).
WireProblem subgoals_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.task_list_t (num_tasks, tasks[k].id, .encoder, .num_subgoals).
WireProblem task_list_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.embedding_t (stream, episode, encoder, dim).
WireProblem embedding_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.goal_t (stream, episode, task_id).
WireProblem goal_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.error_t (stream, episode, channel, code, text).
WireProblem error_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.following_t (stream, task_id).
WireProblem following_wire_problem(const std::uint8_t* data, std::size_t size);

// The simulator's and the policy's messages.
/// uvd.sim_observation_t (stream, episode, image.size, num_proprio).
WireProblem sim_observation_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.sim_state_t (stream, episode, task_order, nq, num_subtasks).
WireProblem sim_state_wire_problem(const std::uint8_t* data, std::size_t size);
/// uvd.sim_action_t (stream, episode).
WireProblem sim_action_wire_problem(const std::uint8_t* data, std::size_t size);

/// The check of message type `Message`: WireCheckOf<Message>::problem. A type without one does
/// not compile where it is subscribed to (add its check here).
template <typename Message>
struct WireCheckOf {
  static_assert(sizeof(Message) == 0,
                "no wire check for this message type: add one to proto_lcm/wire_check.h");
};
template <>
struct WireCheckOf<uvd::frame_t> {
  static constexpr auto problem = &frame_wire_problem;
};
template <>
struct WireCheckOf<uvd::frame_embedding_t> {
  static constexpr auto problem = &frame_embedding_wire_problem;
};
template <>
struct WireCheckOf<uvd::control_t> {
  static constexpr auto problem = &control_wire_problem;
};
template <>
struct WireCheckOf<bot_core::image_t> {
  static constexpr auto problem = &bot_core_image_wire_problem;
};
template <>
struct WireCheckOf<uvd::task_t> {
  static constexpr auto problem = &task_wire_problem;
};
template <>
struct WireCheckOf<uvd::status_t> {
  static constexpr auto problem = &status_wire_problem;
};
template <>
struct WireCheckOf<uvd::subgoals_t> {
  static constexpr auto problem = &subgoals_wire_problem;
};
template <>
struct WireCheckOf<uvd::task_list_t> {
  static constexpr auto problem = &task_list_wire_problem;
};
template <>
struct WireCheckOf<uvd::embedding_t> {
  static constexpr auto problem = &embedding_wire_problem;
};
template <>
struct WireCheckOf<uvd::goal_t> {
  static constexpr auto problem = &goal_wire_problem;
};
template <>
struct WireCheckOf<uvd::error_t> {
  static constexpr auto problem = &error_wire_problem;
};
template <>
struct WireCheckOf<uvd::following_t> {
  static constexpr auto problem = &following_wire_problem;
};
template <>
struct WireCheckOf<uvd::sim_observation_t> {
  static constexpr auto problem = &sim_observation_wire_problem;
};
template <>
struct WireCheckOf<uvd::sim_state_t> {
  static constexpr auto problem = &sim_state_wire_problem;
};
template <>
struct WireCheckOf<uvd::sim_action_t> {
  static constexpr auto problem = &sim_action_wire_problem;
};

}  // namespace uvd::proto
