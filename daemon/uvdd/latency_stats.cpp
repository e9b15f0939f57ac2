/// @file LatencyStats.

#include "daemon/uvdd/latency_stats.h"

#include <algorithm>
#include <cmath>

namespace uvd::uvdd {

LatencyStats::LatencyStats(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {
  samples_.reserve(capacity_);
}

void LatencyStats::add(std::int64_t nanoseconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (samples_.size() < capacity_) {
    samples_.push_back(nanoseconds);
  } else {
    samples_[next_] = nanoseconds;
    next_ = (next_ + 1) % capacity_;
  }
}

double LatencyStats::percentile_ms(double p) const {
  std::vector<std::int64_t> sorted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sorted = samples_;
  }
  if (sorted.empty()) return 0.0;
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted.size()));
  const std::size_t index =
      std::min(sorted.size() - 1, static_cast<std::size_t>(std::max(1.0, rank)) - 1);
  return static_cast<double>(sorted[index]) / 1e6;
}

}  // namespace uvd::uvdd
