/// @file Tests of goal relaying in distance and budgeted modes.

#include "daemon/core/goal_relay.h"

#include <gtest/gtest.h>

namespace uvd {
namespace {

// Subgoals on the x axis at 1, 2, 3; observations are points on that axis.
Embeddings line_subgoals() {
  Embeddings g(3, 2);
  g << 1, 0, 2, 0, 3, 0;
  return g;
}

Embedding at(float x) {
  Embedding e(2);
  e << x, 0;
  return e;
}

TEST(GoalRelay, DistanceModeSwitchesBelowEpsilonOfTheFirstDistance) {
  RelayParams params;
  params.mode = RelayMode::kDistance;
  GoalRelay relay(line_subgoals(), {}, params);
  RelayStep s = relay.observe(at(0.0f));  // reference distance 1
  EXPECT_EQ(s.goal_index, 0);
  EXPECT_DOUBLE_EQ(s.normalized_distance, 1.0);
  EXPECT_FALSE(s.switched);
  s = relay.observe(at(0.85f));  // 0.15 < 0.2
  EXPECT_NEAR(s.normalized_distance, 0.15, 1e-6);
  EXPECT_TRUE(s.switched);
  EXPECT_EQ(s.next_goal_index, 1);
  s = relay.observe(at(1.0f));  // new reference: 1 from g_1
  EXPECT_EQ(s.goal_index, 1);
  EXPECT_DOUBLE_EQ(s.normalized_distance, 1.0);
  s = relay.observe(at(1.9f));
  EXPECT_TRUE(s.switched);
  relay.observe(at(2.0f));
  s = relay.observe(at(3.0f));
  EXPECT_TRUE(s.switched);
  EXPECT_TRUE(s.done);
  EXPECT_TRUE(relay.done());
  s = relay.observe(at(3.0f));  // stays done
  EXPECT_TRUE(s.done);
  EXPECT_FALSE(s.switched);
  relay.reset();
  EXPECT_EQ(relay.current(), 0);
}

TEST(GoalRelay, BudgetedModeRefusesEarlySwitchesAndForcesLateOnes) {
  RelayParams params;  // budgeted, delta 3
  GoalRelay relay(line_subgoals(), {10, 5, 5}, params);
  relay.observe(at(0.0f));
  // Reached on step 2, but 2 < 10 - 3: refused.
  RelayStep s = relay.observe(at(1.0f));
  EXPECT_LT(s.normalized_distance, params.epsilon);
  EXPECT_FALSE(s.switched);
  for (int step = 3; step <= 6; ++step) EXPECT_FALSE(relay.observe(at(1.0f)).switched) << step;
  s = relay.observe(at(1.0f));  // step 7 = 10 - 3: allowed
  EXPECT_TRUE(s.switched);
  EXPECT_FALSE(s.forced);
  EXPECT_EQ(s.steps_on_goal, 7);
  // Never reaching g_1: forced once steps exceed 5 + 3.
  for (int step = 1; step <= 8; ++step) EXPECT_FALSE(relay.observe(at(-5.0f)).switched) << step;
  s = relay.observe(at(-5.0f));
  EXPECT_TRUE(s.switched);
  EXPECT_TRUE(s.forced);
  EXPECT_EQ(relay.current(), 2);
}

TEST(GoalRelay, RejectsMismatchedInput) {
  EXPECT_THROW(GoalRelay(line_subgoals(), {1, 2}, RelayParams{}), std::invalid_argument);
  EXPECT_THROW(GoalRelay(Embeddings(0, 2), {}, RelayParams{}), std::invalid_argument);
  GoalRelay relay(line_subgoals(), {1, 1, 1}, RelayParams{});
  EXPECT_THROW(relay.observe(Embedding::Zero(3)), std::invalid_argument);
}

TEST(GoalRelay, ZeroReferenceDistanceCountsAsOne) {
  // Budgeted: starting exactly on g_0 (reference 0) is too early to switch, so the next
  // observations on g_0 are normalised by the fallback reference of 1.
  GoalRelay budgeted(line_subgoals(), {10, 5, 5}, RelayParams{});
  RelayStep s = budgeted.observe(at(1.0f));
  EXPECT_DOUBLE_EQ(s.normalized_distance, 0.0);
  EXPECT_FALSE(s.switched);
  s = budgeted.observe(at(1.5f));
  EXPECT_DOUBLE_EQ(s.distance, 0.5);
  EXPECT_DOUBLE_EQ(s.normalized_distance, 0.5);
  s = budgeted.observe(at(-1.0f));
  EXPECT_DOUBLE_EQ(s.normalized_distance, 2.0);

  // Distance mode: each subgoal reached on its first observation (reference 0); once done,
  // the last subgoal's distance is normalised by the same fallback.
  RelayParams params;
  params.mode = RelayMode::kDistance;
  GoalRelay relay(line_subgoals(), {}, params);
  for (float x : {1.0f, 2.0f, 3.0f}) {
    s = relay.observe(at(x));  // exactly on the current subgoal
    EXPECT_DOUBLE_EQ(s.normalized_distance, 0.0) << x;
    EXPECT_TRUE(s.switched) << x;
  }
  ASSERT_TRUE(relay.done());
  s = relay.observe(at(3.25f));
  EXPECT_TRUE(s.done);
  EXPECT_DOUBLE_EQ(s.normalized_distance, 0.25);
}

}  // namespace
}  // namespace uvd
