#pragma once
/// @file Validation of the ids that come in over the bus: stream ids and task ids (which name
/// task files).

#include <optional>
#include <string>
#include <string_view>

namespace uvd::proto {

/// Longest task id accepted.
inline constexpr std::size_t kMaxTaskIdLength = 128;
/// Longest stream id accepted.
inline constexpr std::size_t kMaxStreamIdLength = 64;
/// Longest encoder fingerprint accepted from a sender (frame_embedding_t.encoder).
inline constexpr std::size_t kMaxEncoderFingerprintLength = 256;
/// Longest encoder name accepted from a sender (frame_embedding_t.encoder_name).
inline constexpr std::size_t kMaxEncoderNameLength = 128;

/// Why `id` is not a valid task id (it becomes a file name), or nothing if it is: 1 to 128
/// characters from [A-Za-z0-9._-], not starting with '.', so no separators and no "..".
std::optional<std::string> task_id_problem(const std::string& id);

/// Why `id` is not a valid stream id, or nothing: 1 to 64 printable ASCII characters, no spaces.
std::optional<std::string> stream_id_problem(const std::string& id);

/// Why `fingerprint` is not a valid encoder fingerprint, or nothing: 1 to 256 printable ASCII
/// characters, no spaces.
std::optional<std::string> encoder_fingerprint_problem(const std::string& fingerprint);

/// Why `text` is not printable text, or nothing: at most `limit` bytes of valid UTF-8 without
/// control characters (C0, DEL, C1); empty text is fine (callers that need some check that).
std::optional<std::string> printable_text_problem(std::string_view text, std::size_t limit);

/// `text` safe to print on a terminal or in one log line: every control character (C0, DEL,
/// C1: escape sequences, newlines) and every byte that is not part of valid UTF-8 is written
/// as \xNN, and a backslash as \\; printable UTF-8 is kept as it is.
std::string escape_unprintable(std::string_view text);

}  // namespace uvd::proto
