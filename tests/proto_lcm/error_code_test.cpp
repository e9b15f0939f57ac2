/// @file ErrorCode: one unique wire string per code, read back exactly; the strings are frozen.

#include "proto_lcm/error_code.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace uvd::proto {
namespace {

// kInternalError is the last enumerator: every value up to it is a code.
std::vector<ErrorCode> every_enumerator() {
  std::vector<ErrorCode> codes;
  for (int i = 0; i <= static_cast<int>(ErrorCode::kInternalError); ++i)
    codes.push_back(static_cast<ErrorCode>(i));
  return codes;
}

TEST(ErrorCode, EveryCodeHasAUniqueWireNameThatReadsBack) {
  std::set<std::string_view> names;
  for (const ErrorCode code : every_enumerator()) {
    const std::string_view name = wire_name(code);
    EXPECT_FALSE(name.empty());
    EXPECT_TRUE(names.insert(name).second) << "two codes share '" << name << "'";
    EXPECT_EQ(error_code_from_wire(name), code) << name;
  }
  EXPECT_EQ(all_error_codes(), every_enumerator());
}

TEST(ErrorCode, UnknownWireNamesAreNotGuessed) {
  EXPECT_EQ(error_code_from_wire(""), std::nullopt);
  EXPECT_EQ(error_code_from_wire("Bad_Field"), std::nullopt);
  EXPECT_EQ(error_code_from_wire("bad_field "), std::nullopt);
  EXPECT_EQ(error_code_from_wire("a_code_of_a_later_version"), std::nullopt);
}

// Clients and scripts compare error_t.code with these strings: they never change.
TEST(ErrorCode, WireNamesAreFrozen) {
  const std::vector<std::pair<ErrorCode, std::string_view>> frozen = {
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
  ASSERT_EQ(frozen.size(), every_enumerator().size());
  for (const auto& [code, name] : frozen) EXPECT_EQ(wire_name(code), name);
}

TEST(ErrorCode, ProtocolErrorCarriesItsCode) {
  const ProtocolError e(ErrorCode::kEmptyDemo, "demo: no frame");
  EXPECT_EQ(e.code(), ErrorCode::kEmptyDemo);
  EXPECT_STREQ(e.what(), "demo: no frame");
}

}  // namespace
}  // namespace uvd::proto
