/// @file IndexRanges: merged ranges, what an add newly covers, and counts.

#include "daemon/uvdd/index_ranges.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>

namespace uvd::uvdd {
namespace {

TEST(IndexRanges, AddReportsOnlyWhatIsNew) {
  IndexRanges r;
  EXPECT_TRUE(r.add(5));
  EXPECT_FALSE(r.add(5));
  const auto added = r.add(3, 9);
  ASSERT_TRUE(added);
  EXPECT_EQ(added->first, 3);
  EXPECT_EQ(added->last, 9);
  EXPECT_FALSE(r.add(4, 8));
  EXPECT_EQ(r.count(), 7);
  EXPECT_EQ(r.max(), 9);
  EXPECT_TRUE(r.add(10));  // adjacent: merged
  EXPECT_EQ(r.indices(), (std::vector<int>{3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(IndexRanges, LargestRangeIsOneEntry) {
  IndexRanges r;
  const int top = std::numeric_limits<int>::max();
  ASSERT_TRUE(r.add(0, top));
  EXPECT_EQ(r.count(), std::int64_t{top} + 1);
  EXPECT_TRUE(r.contains(top));
  EXPECT_FALSE(r.add(top));
}

TEST(IndexRanges, MatchesASetOnRandomAdds) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> start(0, 300);
  std::uniform_int_distribution<int> length(0, 12);
  IndexRanges r;
  std::set<int> expected;
  for (int k = 0; k < 2000; ++k) {
    const int first = start(rng);
    const int last = first + length(rng);
    std::optional<int> lo, hi;
    for (int i = first; i <= last; ++i) {
      if (expected.insert(i).second) {
        if (!lo) lo = i;
        hi = i;
      }
    }
    const auto added = r.add(first, last);
    ASSERT_EQ(added.has_value(), lo.has_value()) << first << ".." << last;
    if (added) {
      EXPECT_EQ(added->first, *lo);
      EXPECT_EQ(added->last, *hi);
    }
    ASSERT_EQ(r.count(), static_cast<std::int64_t>(expected.size()));
  }
  EXPECT_EQ(r.indices(), std::vector<int>(expected.begin(), expected.end()));
  for (int i = 0; i < 320; ++i) EXPECT_EQ(r.contains(i), expected.count(i) == 1) << i;
}

}  // namespace
}  // namespace uvd::uvdd
