/// @file The wire strings of ErrorCode.

#include "proto_lcm/error_code.h"

#include <utility>

namespace uvd::proto {
namespace {

using Entry = std::pair<ErrorCode, std::string_view>;

const std::vector<Entry>& table() {
  static const std::vector<Entry> entries = {
      {ErrorCode::kMalformedMessage, "malformed_message"},
      {ErrorCode::kBadStream, "bad_stream"},
      {ErrorCode::kTooManyStreams, "too_many_streams"},
      {ErrorCode::kStreamNotAllowed, "stream_not_allowed"},
      {ErrorCode::kRateLimited, "rate_limited"},
      {ErrorCode::kTooLarge, "too_large"},
      {ErrorCode::kBadField, "bad_field"},
      {ErrorCode::kBadCommand, "bad_command"},
      {ErrorCode::kBadTaskId, "bad_task_id"},
      {ErrorCode::kDecodeFailed, "decode_failed"},
      {ErrorCode::kNoDemo, "no_demo"},
      {ErrorCode::kDemoActive, "demo_active"},
      {ErrorCode::kDemoAbandoned, "demo_abandoned"},
      {ErrorCode::kDemoGap, "demo_gap"},
      {ErrorCode::kDemoOutOfOrder, "demo_out_of_order"},
      {ErrorCode::kDemoOverflow, "demo_overflow"},
      {ErrorCode::kDemoIncomplete, "demo_incomplete"},
      {ErrorCode::kDemoTooLong, "demo_too_long"},
      {ErrorCode::kDemoTimeout, "demo_timeout"},
      {ErrorCode::kEmptyDemo, "empty_demo"},
      {ErrorCode::kBadEmbedding, "bad_embedding"},
      {ErrorCode::kTaskExists, "task_exists"},
      {ErrorCode::kUnknownTask, "unknown_task"},
      {ErrorCode::kEncoderMismatch, "encoder_mismatch"},
      {ErrorCode::kNoTask, "no_task"},
      {ErrorCode::kStorageFailed, "storage_failed"},
      {ErrorCode::kShuttingDown, "shutting_down"},
      {ErrorCode::kOverMemory, "over_memory"},
      {ErrorCode::kInternalError, "internal_error"},
  };
  return entries;
}

}  // namespace

const std::vector<ErrorCode>& all_error_codes() {
  static const std::vector<ErrorCode> codes = [] {
    std::vector<ErrorCode> out;
    for (const auto& [code, name] : table()) out.push_back(code);
    return out;
  }();
  return codes;
}

std::string_view wire_name(ErrorCode code) {
  for (const auto& [c, name] : table()) {
    if (c == code) return name;
  }
  return "internal_error";
}

std::optional<ErrorCode> error_code_from_wire(std::string_view name) {
  for (const auto& [code, n] : table()) {
    if (n == name) return code;
  }
  return std::nullopt;
}

}  // namespace uvd::proto
