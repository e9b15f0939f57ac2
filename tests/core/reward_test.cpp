/// @file Tests of the UVD reward (Appendix A, Eq. 8), term by term.

#include "daemon/core/reward.h"

#include <gtest/gtest.h>

namespace uvd {
namespace {

Embeddings line_subgoals() {
  Embeddings g(2, 1);
  g << 2, 4;  // d(g_0; g_1) = 2
  return g;
}

Embedding at(float x) { return Embedding::Constant(1, x); }

TEST(Reward, FirstStepHasNoProgressAndSetsTheFirstDivisor) {
  RewardShaper shaper(line_subgoals(), RewardParams{});
  const RewardTerms t = shaper.step(at(0.0f), 0);  // d = 2 -> divisor 2
  EXPECT_DOUBLE_EQ(t.progress, 0.0);
  EXPECT_DOUBLE_EQ(t.normalized_distance, 1.0);
  EXPECT_DOUBLE_EQ(t.final_normalized_distance, 2.0);  // 4 / d(g_0; g_1)
  EXPECT_DOUBLE_EQ(t.total, 0.0);
}

TEST(Reward, ProgressIsClippedAndScaledBonusesAdd) {
  RewardParams params;
  RewardShaper shaper(line_subgoals(), params);
  shaper.step(at(0.0f), 0);
  RewardTerms t = shaper.step(at(1.0f), 0);  // dn 1 -> 0.5
  EXPECT_DOUBLE_EQ(t.progress, 5.0 * 0.5);
  EXPECT_DOUBLE_EQ(t.subgoal_bonus, 0.0);
  t = shaper.step(at(1.9f), 0);  // dn 0.05 < 0.2
  EXPECT_NEAR(t.progress, 5.0 * 0.45, 1e-6);
  EXPECT_DOUBLE_EQ(t.subgoal_bonus, 3.0);
  EXPECT_DOUBLE_EQ(t.final_bonus, 0.0);
  // Same subgoal for both frames of the progress term: o_{t-1} is measured to g_1 here.
  t = shaper.step(at(3.8f), 1);  // dn(1.9; g_1) = 1.05, dn(3.8; g_1) = 0.1
  EXPECT_NEAR(t.progress, 5.0 * 0.95, 1e-6);
  EXPECT_DOUBLE_EQ(t.subgoal_bonus, 3.0);
  EXPECT_DOUBLE_EQ(t.final_bonus, 6.0);
  EXPECT_NEAR(t.total, t.progress + 9.0, 1e-12);
  t = shaper.step(at(-20.0f), 1);  // a huge step back: clipped to -1
  EXPECT_DOUBLE_EQ(t.progress, -5.0);
}

TEST(Reward, FinalGoalBaselineUsesTheLastSubgoalAndNoSubgoalBonus) {
  RewardParams params;
  params.final_goal_only = true;
  RewardShaper shaper(line_subgoals(), params);
  RewardTerms t = shaper.step(at(0.0f), 0);  // divisor d(o_0; g_m) = 4
  EXPECT_DOUBLE_EQ(t.normalized_distance, 1.0);
  t = shaper.step(at(3.9f), 0);
  EXPECT_NEAR(t.progress, 5.0 * (1.0 - 0.025), 1e-6);
  EXPECT_DOUBLE_EQ(t.subgoal_bonus, 0.0);
  EXPECT_DOUBLE_EQ(t.final_bonus, 6.0);
}

TEST(Reward, ResetStartsANewEpisode) {
  RewardShaper shaper(line_subgoals(), RewardParams{});
  shaper.step(at(0.0f), 0);
  shaper.step(at(1.0f), 0);
  shaper.reset();
  const RewardTerms t = shaper.step(at(1.0f), 0);  // new divisor 1
  EXPECT_DOUBLE_EQ(t.progress, 0.0);
  EXPECT_DOUBLE_EQ(t.normalized_distance, 1.0);
}

TEST(Reward, RejectsBadInput) {
  EXPECT_THROW(RewardShaper(Embeddings(0, 1), RewardParams{}), std::invalid_argument);
  RewardShaper shaper(line_subgoals(), RewardParams{});
  EXPECT_THROW(shaper.step(Embedding::Zero(2), 0), std::invalid_argument);
  EXPECT_THROW(shaper.step(at(0.0f), -1), std::invalid_argument);
}

}  // namespace
}  // namespace uvd
