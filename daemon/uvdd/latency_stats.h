#pragma once
/// @file Percentiles of recent latencies.

#include <cstdint>
#include <mutex>
#include <vector>

namespace uvd::uvdd {

/// Keeps the last `capacity` latency samples; thread-safe.
class LatencyStats {
 public:
  /// `capacity` >= 1 samples are kept.
  explicit LatencyStats(std::size_t capacity = 1024);

  /// Adds one sample, in nanoseconds.
  void add(std::int64_t nanoseconds);
  /// The p-th percentile (0..100) of the kept samples in milliseconds (nearest rank), 0 if none.
  double percentile_ms(double p) const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::int64_t> samples_;
  std::size_t next_ = 0;
  std::size_t capacity_;
};

}  // namespace uvd::uvdd
