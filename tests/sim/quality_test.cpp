/// @file Scoring subgoals against ground-truth completions.

#include "sim/quality.h"

#include <gtest/gtest.h>

namespace uvd::sim {
namespace {

TEST(Quality, ScoresCountHitsWithinTolerance) {
  const SubgoalScore s = score_subgoals({10, 30, 52, 99}, {12, 45, 58, 99}, 5);
  EXPECT_EQ(s.ground_truth, 4);
  EXPECT_EQ(s.hits, 2);  // 12 (by 10) and 99; 45 and 58 are 7 and 6 away from 52
  EXPECT_EQ(s.subgoals, 4);
  EXPECT_EQ(s.precise, 2);  // 10 and 99; 30 is 15 away from 45, 52 is 6 away from 58
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.subgoals_per_subtask(), 1.0);
  // Two subgoals near one completion: one hit, both precise.
  const SubgoalScore crowded = score_subgoals({40, 44}, {42, 80}, 5);
  EXPECT_EQ(crowded.hits, 1);
  EXPECT_EQ(crowded.precise, 2);
  const SubgoalScore none = score_subgoals({}, {}, 5);
  EXPECT_DOUBLE_EQ(none.recall(), 0.0);
  EXPECT_DOUBLE_EQ(none.precision(), 0.0);
}

}  // namespace
}  // namespace uvd::sim
