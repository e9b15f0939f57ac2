/// @file ErrorLimiter.

#include "daemon/uvdd/error_limiter.h"

#include <iterator>
#include <utility>

namespace uvd::uvdd {
namespace {

// Buckets kept before the forgettable ones are dropped; stream ids are at most this long in
// the key (longer ones are bad ids anyway).
constexpr std::size_t kPruneAbove = 4096;
constexpr std::size_t kKeyLength = 64;

}  // namespace

const ErrorRateLimit& ErrorLimiter::limit_of(proto::ErrorCode code) const {
  const auto it = per_code_.find(code);
  return it != per_code_.end() ? it->second : limit_;
}

bool ErrorLimiter::refill(Bucket& bucket, const ErrorRateLimit& limit, std::int64_t now_ns) const {
  bucket.tokens.refill(limit.per_second, limit.burst, now_ns);
  return bucket.tokens.tokens >= limit.burst && bucket.suppressed == 0;
}

std::optional<std::int64_t> ErrorLimiter::admit(const std::string& stream, proto::ErrorCode code,
                                                std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (buckets_.size() > kPruneAbove) {
    for (auto it = buckets_.begin(); it != buckets_.end();)
      it = refill(it->second, limit_of(it->first.second), now_ns) ? buckets_.erase(it)
                                                                  : std::next(it);
  }
  const ErrorRateLimit& limit = limit_of(code);
  auto [it, inserted] = buckets_.try_emplace({stream.substr(0, kKeyLength), code});
  Bucket& bucket = it->second;
  if (inserted) bucket.tokens = TokenBucket::full(limit.burst, now_ns);
  if (total_ && !total_started_) {
    total_tokens_ = TokenBucket::full(total_->burst, now_ns);
    total_started_ = true;
  }
  // The pair's budget first (its token is spent even when the total then refuses).
  if (!bucket.tokens.take(limit.per_second, limit.burst, now_ns) ||
      (total_ && !total_tokens_.take(total_->per_second, total_->burst, now_ns))) {
    ++bucket.suppressed;
    ++suppressed_;
    return std::nullopt;
  }
  return std::exchange(bucket.suppressed, 0);
}

std::int64_t ErrorLimiter::suppressed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return suppressed_;
}

std::size_t ErrorLimiter::buckets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return buckets_.size();
}

}  // namespace uvd::uvdd
