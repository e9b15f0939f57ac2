/// @file ErrorLimiter: a burst, then the rate, per stream and code, with the suppressed counted.

#include "daemon/uvdd/error_limiter.h"

#include <gtest/gtest.h>

#include <string>

namespace uvd::uvdd {
namespace {

using proto::ErrorCode;
constexpr std::int64_t kSecond = 1'000'000'000;

TEST(ErrorLimiter, ACodeWithItsOwnLimitKeepsIt) {
  ErrorLimiter limiter({5, 1.0}, {{ErrorCode::kNoTask, {1, 0.5}}});
  EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, 0), 0);
  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, kSecond), std::nullopt);
  EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, 2 * kSecond), 20);  // the reminder
  for (int k = 0; k < 5; ++k) EXPECT_EQ(limiter.admit("s", ErrorCode::kBadField, 0), 0);
  EXPECT_EQ(limiter.admit("s", ErrorCode::kBadField, 0), std::nullopt);
}

TEST(ErrorLimiter, BurstThenRateWithTheSuppressedCountOnTheNextOne) {
  ErrorLimiter limiter({3, 2.0});
  for (int k = 0; k < 3; ++k) EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, 0), 0);
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, 1000), std::nullopt);
  // Another code and another stream have their own budgets.
  EXPECT_EQ(limiter.admit("s", ErrorCode::kDecodeFailed, 1000), 0);
  EXPECT_EQ(limiter.admit("t", ErrorCode::kNoTask, 1000), 0);
  // Half a second refills one token at 2 per second.
  EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, kSecond / 2), 10);
  EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, kSecond / 2), std::nullopt);
  EXPECT_EQ(limiter.suppressed(), 11);
  // A long quiet spell refills the burst, no more.
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(limiter.admit("s", ErrorCode::kNoTask, 100 * kSecond));
  EXPECT_EQ(limiter.admit("s", ErrorCode::kNoTask, 100 * kSecond), std::nullopt);
}

TEST(ErrorLimiter, AFloodWithANewIdPerErrorIsHeldToTheTotalBudget) {
  ErrorLimiter limiter({5, 1.0}, {}, ErrorRateLimit{10, 20.0});
  // 1000 errors in one second, each from a new stream id: every pair's budget lets its one
  // error through, the total lets 10 + 20 through.
  int published = 0;
  for (int k = 0; k < 1000; ++k) {
    if (limiter.admit("junk" + std::to_string(k), ErrorCode::kBadStream, k * (kSecond / 1000)))
      ++published;
  }
  EXPECT_LE(published, 31);
  EXPECT_GE(published, 29);
  EXPECT_EQ(limiter.suppressed(), 1000 - published);
  // A quiet second later a good stream's error goes out again.
  EXPECT_EQ(limiter.admit("good", ErrorCode::kNoTask, 3 * kSecond), 0);
  // Without a total the same flood passes entirely (the finding).
  ErrorLimiter per_pair({5, 1.0});
  int passed = 0;
  for (int k = 0; k < 1000; ++k)
    passed += per_pair.admit("junk" + std::to_string(k), ErrorCode::kBadStream, 0) ? 1 : 0;
  EXPECT_EQ(passed, 1000);
}

TEST(ErrorLimiter, MemoryStaysBoundedUnderAFloodOfIds) {
  ErrorLimiter limiter({1, 1.0});
  // Distinct ids, each quiet afterwards: forgotten once their bucket is full again.
  for (int k = 0; k < 100000; ++k)
    EXPECT_EQ(limiter.admit("junk" + std::to_string(k), ErrorCode::kBadStream,
                            static_cast<std::int64_t>(k) * kSecond),
              0);
  EXPECT_LE(limiter.buckets(), 4097u);
}

}  // namespace
}  // namespace uvd::uvdd
