#pragma once
/// @file Validation of the ids that come in over the bus: stream ids and task ids (which name
/// task files).

#include <optional>
#include <string>

namespace uvd::proto {

/// Longest task id accepted.
inline constexpr std::size_t kMaxTaskIdLength = 128;
/// Longest stream id accepted.
inline constexpr std::size_t kMaxStreamIdLength = 64;

/// Why `id` is not a valid task id (it becomes a file name), or nothing if it is: 1 to 128
/// characters from [A-Za-z0-9._-], not starting with '.', so no separators and no "..".
std::optional<std::string> task_id_problem(const std::string& id);

/// Why `id` is not a valid stream id, or nothing: 1 to 64 printable ASCII characters, no spaces.
std::optional<std::string> stream_id_problem(const std::string& id);

}  // namespace uvd::proto
