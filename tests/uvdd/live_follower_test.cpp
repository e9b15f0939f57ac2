/// @file LiveFollower: goal_t fields from the relay (distance and budgeted) or the nearest demo
/// frame, rewards from the core's shaper, episodes restarting both.

#include "daemon/uvdd/live_follower.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "uvd/control_t.hpp"

namespace uvd::uvdd {
namespace {

// Points on the x axis of a 2-D embedding space.
Embedding at(float x) {
  Embedding e(2);
  e << x, 0;
  return e;
}

Embeddings rows_at(const std::vector<float>& xs) {
  Embeddings m(static_cast<Eigen::Index>(xs.size()), 2);
  for (std::size_t i = 0; i < xs.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = at(xs[i]);
  return m;
}

// Inline-style subgoals at x = 1, 2, 3 (goal frames 7, 8, 9 to tell them apart).
FollowSpec line_spec(std::int8_t goal_mode, std::int8_t reward_mode) {
  FollowSpec spec;
  spec.task_id = "line";
  spec.subgoals = rows_at({1, 2, 3});
  spec.budgets = {10, 5, 5};
  spec.goal_frames = {7, 8, 9};
  spec.goal_mode = goal_mode;
  spec.reward_mode = reward_mode;
  return spec;
}

// A stored demo of six frames at x = 0..5 (demo frame numbers 10..15), two subgoals at rows 2
// and 5.
std::shared_ptr<const StoredTask> demo_task() {
  uvd::task_t record{};
  record.id = "demo";
  record.num_frames = 6;
  record.dim = 2;
  for (int t = 0; t < 6; ++t) {
    record.embeddings.push_back({static_cast<float>(t), 0.0f});
    record.frame_indices.push_back(10 + t);
    record.labels.push_back(t < 3 ? 0 : 1);
  }
  record.num_subgoals = 2;
  record.subgoals = {2, 5};
  record.budgets = {3, 3};
  return make_stored_task(record);
}

// The goal and reward fields must be what the core's relay and shaper give.
void expect_matches_core(const uvd::goal_t& got, const RelayStep& relay, const RewardTerms& reward,
                         const std::string& where) {
  EXPECT_EQ(got.goal_index, relay.goal_index) << where;
  EXPECT_EQ(got.next_goal_index, relay.next_goal_index) << where;
  EXPECT_EQ(got.num_goals, relay.num_goals) << where;
  EXPECT_EQ(got.steps_on_goal, relay.steps_on_goal) << where;
  EXPECT_DOUBLE_EQ(got.distance, relay.distance) << where;
  EXPECT_DOUBLE_EQ(got.normalized_distance, relay.normalized_distance) << where;
  EXPECT_EQ(got.switched, relay.switched) << where;
  EXPECT_EQ(got.forced, relay.forced) << where;
  EXPECT_EQ(got.done, relay.done) << where;
  EXPECT_DOUBLE_EQ(got.reward.progress, reward.progress) << where;
  EXPECT_DOUBLE_EQ(got.reward.subgoal_bonus, reward.subgoal_bonus) << where;
  EXPECT_DOUBLE_EQ(got.reward.final_bonus, reward.final_bonus) << where;
  EXPECT_DOUBLE_EQ(got.reward.total, reward.total) << where;
  EXPECT_DOUBLE_EQ(got.reward.normalized_distance, reward.normalized_distance) << where;
  EXPECT_DOUBLE_EQ(got.reward.final_normalized_distance, reward.final_normalized_distance) << where;
}

TEST(LiveFollower, DistanceModeFollowsTheRelayAndTheShaper) {
  const FollowSpec spec =
      line_spec(uvd::control_t::GOAL_MODE_DISTANCE, uvd::control_t::REWARD_MODE_UVD);
  LiveFollower follower(spec, RelayParams{}, RewardParams{});
  RelayParams distance_relay;
  distance_relay.mode = RelayMode::kDistance;
  GoalRelay relay(spec.subgoals, {}, distance_relay);
  RewardShaper shaper(spec.subgoals, RewardParams{});
  std::vector<int> switches;
  const std::vector<float> xs = {0.0f, 0.5f, 0.85f, 1.0f, 1.5f, 1.9f, 2.0f, 3.0f, 3.0f};
  for (std::size_t t = 0; t < xs.size(); ++t) {
    const uvd::goal_t got = follower.step("ep", at(xs[t]));
    const RelayStep want = relay.observe(at(xs[t]));
    expect_matches_core(got, want, shaper.step(at(xs[t]), want.goal_index),
                        "t=" + std::to_string(t));
    EXPECT_EQ(got.task_id, "line");
    EXPECT_EQ(got.goal_mode, uvd::control_t::GOAL_MODE_DISTANCE);
    EXPECT_EQ(got.reward_mode, uvd::control_t::REWARD_MODE_UVD);
    EXPECT_EQ(got.nearest_frame, -1);
    EXPECT_EQ(got.goal_frame, spec.goal_frames[got.goal_index]) << t;
    EXPECT_EQ(got.next_goal_frame,
              got.next_goal_index < 3 ? spec.goal_frames[got.next_goal_index] : -1)
        << t;
    if (got.switched) switches.push_back(static_cast<int>(t));
  }
  // Switches at 0.85 (0.15 < 0.2 of the first distance), 1.9 and 3.0; done from then on.
  EXPECT_EQ(switches, (std::vector<int>{2, 5, 7}));
  EXPECT_TRUE(follower.step("ep", at(2.5f)).done);
}

TEST(LiveFollower, BudgetedModeHoldsTheRelayToTheBudgets) {
  LiveFollower follower(
      line_spec(uvd::control_t::GOAL_MODE_BUDGETED, uvd::control_t::REWARD_MODE_UVD), RelayParams{},
      RewardParams{});
  follower.step("ep", at(0.0f));
  // On g_0 at step 2 of a budget of 10 (delta 3): too early, no switch.
  uvd::goal_t g = follower.step("ep", at(1.0f));
  EXPECT_FALSE(g.switched);
  EXPECT_EQ(g.next_goal_index, 0);
  for (int step = 3; step <= 6; ++step) EXPECT_FALSE(follower.step("ep", at(1.0f)).switched);
  g = follower.step("ep", at(1.0f));  // step 7 = 10 - 3
  EXPECT_TRUE(g.switched);
  EXPECT_FALSE(g.forced);
  EXPECT_EQ(g.steps_on_goal, 7);
  EXPECT_EQ(g.next_goal_index, 1);
}

TEST(LiveFollower, ANewEpisodeStartsOverAndTheSameEpisodeGoesOn) {
  LiveFollower follower(
      line_spec(uvd::control_t::GOAL_MODE_DISTANCE, uvd::control_t::REWARD_MODE_UVD), RelayParams{},
      RewardParams{});
  follower.step("a", at(0.0f));
  EXPECT_TRUE(follower.step("a", at(0.85f)).switched);
  uvd::goal_t g = follower.step("a", at(1.0f));
  EXPECT_EQ(g.goal_index, 1);
  EXPECT_NE(g.reward.progress, 0.0);
  // Episode b: the relay is back on g_0 and the reward has no previous observation.
  g = follower.step("b", at(1.5f));
  EXPECT_EQ(g.goal_index, 0);
  EXPECT_EQ(g.steps_on_goal, 1);
  EXPECT_DOUBLE_EQ(g.normalized_distance, 1.0);
  EXPECT_DOUBLE_EQ(g.reward.progress, 0.0);
  EXPECT_DOUBLE_EQ(g.reward.normalized_distance, 1.0);  // divisor: this first distance
  // Still episode b: no restart.
  g = follower.step("b", at(1.05f));
  EXPECT_EQ(g.steps_on_goal, 2);
  EXPECT_TRUE(g.switched);
  EXPECT_GT(g.reward.progress, 0.0);
  // reset() starts over within the episode too.
  follower.reset();
  g = follower.step("b", at(0.0f));
  EXPECT_EQ(g.goal_index, 0);
  EXPECT_EQ(g.steps_on_goal, 1);
  EXPECT_DOUBLE_EQ(g.reward.progress, 0.0);
}

TEST(LiveFollower, FinalGoalRewardModeUsesTheBaselineShaper) {
  const FollowSpec spec =
      line_spec(uvd::control_t::GOAL_MODE_DISTANCE, uvd::control_t::REWARD_MODE_FINAL_GOAL);
  LiveFollower follower(spec, RelayParams{}, RewardParams{});
  RewardParams baseline;
  baseline.final_goal_only = true;
  RewardShaper shaper(spec.subgoals, baseline);
  for (float x : {0.0f, 1.0f, 2.0f, 2.9f}) {
    const uvd::goal_t got = follower.step("ep", at(x));
    EXPECT_EQ(got.reward_mode, uvd::control_t::REWARD_MODE_FINAL_GOAL);
    const RewardTerms want = shaper.step(at(x), got.goal_index);
    EXPECT_DOUBLE_EQ(got.reward.normalized_distance, want.normalized_distance) << x;
    EXPECT_DOUBLE_EQ(got.reward.total, want.total) << x;
    EXPECT_DOUBLE_EQ(got.reward.subgoal_bonus, 0.0) << x;  // on g_0 at x = 1: no bonus
  }
}

TEST(LiveFollower, NearestModeReportsTheNearestDemoFrameAndItsSubgoal) {
  FollowSpec spec;
  spec.task_id = "demo";
  spec.task = demo_task();
  spec.subgoals = spec.task->subgoals;
  spec.budgets = spec.task->budgets;
  spec.goal_frames = {12, 15};
  spec.goal_mode = uvd::control_t::GOAL_MODE_NEAREST;
  spec.reward_mode = uvd::control_t::REWARD_MODE_UVD;
  LiveFollower follower(spec, RelayParams{}, RewardParams{});

  uvd::goal_t g = follower.step("ep", at(0.2f));  // nearest: row 0, label 0
  EXPECT_EQ(g.nearest_frame, 10);
  EXPECT_EQ(g.goal_index, 0);
  EXPECT_EQ(g.next_goal_index, 0);
  EXPECT_EQ(g.goal_frame, 12);
  EXPECT_NEAR(g.distance, 1.8, 1e-6);
  EXPECT_FALSE(g.switched);
  EXPECT_FALSE(g.done);

  g = follower.step("ep", at(3.9f));  // row 4, label 1; 1.1 / d(g_0, g_1) = 1.1 / 3 from g_1
  EXPECT_EQ(g.nearest_frame, 14);
  EXPECT_EQ(g.goal_index, 1);
  EXPECT_EQ(g.goal_frame, 15);
  EXPECT_NEAR(g.distance, 1.1, 1e-6);
  EXPECT_NEAR(g.normalized_distance, 1.1 / 3, 1e-6);
  EXPECT_FALSE(g.done);

  g = follower.step("ep", at(4.9f));  // row 5, on the last subgoal within epsilon
  EXPECT_EQ(g.nearest_frame, 15);
  EXPECT_EQ(g.goal_index, 1);
  EXPECT_NEAR(g.reward.final_normalized_distance, 0.1 / 3, 1e-6);
  EXPECT_TRUE(g.done);
}

}  // namespace
}  // namespace uvd::uvdd
