#pragma once
/// @file Checks of the input messages' raw bytes before lcm-gen decodes them. The generated
/// decode() allocates whatever an array's length field declares before it reads the elements,
/// so a small message declaring 2^31 elements costs gigabytes; these checks walk the encoding
/// and compare every declared count with the bytes that actually follow, without allocating.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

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

}  // namespace uvd::proto
