#pragma once
/// @file A token bucket: `rate` tokens per second, at most `burst` saved up.

#include <algorithm>
#include <cstdint>

namespace uvd::uvdd {

/// The state of one bucket; the rate and burst are the caller's (shared by many buckets).
struct TokenBucket {
  double tokens = 0;             ///< Tokens available.
  std::int64_t refilled_ns = 0;  ///< Steady time of the last refill.

  /// A full bucket at `now_ns`.
  static TokenBucket full(double burst, std::int64_t now_ns) { return {burst, now_ns}; }

  /// Adds what `rate` earned since the last refill, up to `burst`.
  void refill(double rate, double burst, std::int64_t now_ns) {
    const double elapsed_s = static_cast<double>(now_ns - refilled_ns) * 1e-9;
    tokens = std::min(burst, tokens + std::max(0.0, elapsed_s) * rate);
    refilled_ns = now_ns;
  }
  /// Refills, then takes one token if there is one; false if not.
  bool take(double rate, double burst, std::int64_t now_ns) {
    refill(rate, burst, now_ns);
    if (tokens < 1.0) return false;
    tokens -= 1.0;
    return true;
  }
};

}  // namespace uvd::uvdd
