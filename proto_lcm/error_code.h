#pragma once
/// @file The error codes of uvd.error_t: one enum, one wire string each.

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace uvd::proto {

/// Why an input was rejected or went wrong; error_t.code carries wire_name(code).
enum class ErrorCode {
  kMalformedMessage,  ///< undecodable bytes on an input channel
  kBadStream,         ///< the stream id is not acceptable
  kTooManyStreams,    ///< the daemon tracks --max-streams streams already
  kStreamNotAllowed,  ///< the stream id matches no --allow-streams pattern
  kRateLimited,       ///< the stream sent more than --max-stream-rate messages per second
  kTooLarge,          ///< a frame over --max-frame-bytes
  kBadField,          ///< a field has a bad value (the text names it)
  kBadCommand,        ///< an unknown or misplaced command
  kBadTaskId,         ///< a task or episode id is not acceptable
  kDecodeFailed,      ///< an image could not be decoded or embedded
  kNoDemo,            ///< a demo frame or END_DEMO without a matching BEGIN_DEMO
  kDemoActive,        ///< BEGIN_DEMO for a demo already being recorded
  kDemoAbandoned,     ///< an unfinished demo was discarded
  kDemoGap,           ///< demo frames never arrived
  kDemoOutOfOrder,    ///< a demo frame arrived after a later one
  kDemoOverflow,      ///< the demo queue was full; the frame is recorded missing
  kDemoIncomplete,    ///< the finished demo misses frames (refused above max-missing-fraction)
  kDemoTooLong,       ///< a demo frame beyond max-demo-frames
  kDemoTimeout,       ///< an open demo got no input for demo-idle-timeout: closed without END_DEMO
  kEmptyDemo,         ///< the demo has no frames to decompose
  kBadEmbedding,      ///< NaN or Inf in an embedding
  kTaskExists,        ///< the task id is taken; tasks are never overwritten
  kUnknownTask,       ///< no task of that id
  kEncoderMismatch,   ///< embeddings of different encoders are not comparable
  kNoTask,            ///< a live frame on a stream that follows no task
  kStorageFailed,     ///< the task could not be written or deleted
  kShuttingDown,      ///< the daemon is stopping
  kOverMemory,        ///< a new demo or a demo frame refused: uvdd holds too much of --max-memory
  kInternalError,     ///< a bug: the daemon's last line of defence
};

/// Every code, in declaration order.
const std::vector<ErrorCode>& all_error_codes();

/// The string error_t.code carries, e.g. "decode_failed".
std::string_view wire_name(ErrorCode code);

/// The code of a wire string; nullopt for a string this version does not know.
std::optional<ErrorCode> error_code_from_wire(std::string_view name);

/// An error that knows its code, so the daemon reports it without guessing from the type.
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(ErrorCode code, const std::string& text) : std::runtime_error(text), code_(code) {}
  /// The code to report.
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace uvd::proto
