#pragma once
/// @file Rate limiting of repeated errors: a token bucket per stream and error code, counting
/// what it holds back.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "daemon/uvdd/token_bucket.h"
#include "proto_lcm/error_code.h"

namespace uvd::uvdd {

/// How many errors of one code on one stream go out.
struct ErrorRateLimit {
  int burst = 5;            ///< Published back to back.
  double per_second = 1.0;  ///< Published per second beyond the burst.
};

/// Decides which errors are published. Thread-safe; memory stays bounded whatever the ids.
class ErrorLimiter {
 public:
  /// Limits every (stream, code) pair to `limit`, or to the limit `per_code` gives its code,
  /// and all errors together to `total` (a flood with a new stream id per message passes every
  /// pair's budget, not this one).
  explicit ErrorLimiter(ErrorRateLimit limit,
                        std::map<proto::ErrorCode, ErrorRateLimit> per_code = {},
                        std::optional<ErrorRateLimit> total = std::nullopt)
      : limit_(limit), per_code_(std::move(per_code)), total_(total) {}

  /// Called for each error at steady time `now_ns`: nullopt if it is to be suppressed, else
  /// how many errors of the same stream and code were suppressed since the last published one.
  std::optional<std::int64_t> admit(const std::string& stream, proto::ErrorCode code,
                                    std::int64_t now_ns);
  /// Errors suppressed since start.
  std::int64_t suppressed() const;
  /// (stream, code) pairs remembered now.
  std::size_t buckets() const;

 private:
  struct Bucket {
    TokenBucket tokens;
    std::int64_t suppressed = 0;
  };
  // Refills `bucket` up to now_ns; true if it is full and owes no suppressed count (forgettable).
  bool refill(Bucket& bucket, const ErrorRateLimit& limit, std::int64_t now_ns) const;
  const ErrorRateLimit& limit_of(proto::ErrorCode code) const;

  ErrorRateLimit limit_;
  std::map<proto::ErrorCode, ErrorRateLimit> per_code_;
  std::optional<ErrorRateLimit> total_;
  TokenBucket total_tokens_;
  bool total_started_ = false;
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, proto::ErrorCode>, Bucket> buckets_;
  std::int64_t suppressed_ = 0;
};

}  // namespace uvd::uvdd
