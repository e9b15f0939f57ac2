/// @file Tests of the baseline subgoal selections.

#include "daemon/core/baselines.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace uvd {
namespace {

TEST(Baselines, FinalGoalIsTheLastFrame) {
  EXPECT_EQ(final_goal_subgoals(10), std::vector<int>{9});
  EXPECT_THROW(final_goal_subgoals(0), std::invalid_argument);
}

TEST(Baselines, EquallySpacedEndsOnTheLastFrame) {
  EXPECT_EQ(equally_spaced_subgoals(100, 4), (std::vector<int>{24, 49, 74, 99}));
  EXPECT_EQ(equally_spaced_subgoals(3, 10), (std::vector<int>{0, 1, 2}));
  EXPECT_THROW(equally_spaced_subgoals(10, 0), std::invalid_argument);
}

TEST(Baselines, NearFutureEveryKFrames) {
  EXPECT_EQ(near_future_subgoals(10, 4), (std::vector<int>{3, 7, 9}));
  EXPECT_EQ(near_future_subgoals(8, 4), (std::vector<int>{3, 7}));
}

TEST(Baselines, UniformWindowHasOneParserForBothSpellings) {
  EXPECT_EQ(parse_uniform_window("uniform:30"), 30);
  EXPECT_EQ(parse_uniform_window("near:7"), 7);
  EXPECT_EQ(parse_uniform_window("uvd"), std::nullopt);
  EXPECT_EQ(parse_uniform_window("uniform"), std::nullopt);
  EXPECT_EQ(parse_uniform_window("equal:3"), std::nullopt);
  for (const std::string bad :
       {"uniform:", "uniform:0", "uniform:3x", "near:-2", "uniform:1000000000", "near: 4"})
    EXPECT_THROW(parse_uniform_window(bad), std::invalid_argument) << bad;
}

TEST(Baselines, RandomIsSeededDistinctAndSorted) {
  const std::vector<int> a = random_subgoals(1000, 6, 42);
  EXPECT_EQ(a, random_subgoals(1000, 6, 42));
  EXPECT_NE(a, random_subgoals(1000, 6, 43));
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a.back(), 999);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), a.size());
  EXPECT_EQ(random_subgoals(3, 10, 1), (std::vector<int>{0, 1, 2}));
}

TEST(Baselines, OracleSortsClipsAndAddsTheLastFrame) {
  EXPECT_EQ(oracle_subgoals(50, {30, 10, 10, 70, -3}), (std::vector<int>{10, 30, 49}));
}

}  // namespace
}  // namespace uvd
