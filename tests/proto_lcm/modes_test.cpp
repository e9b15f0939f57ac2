/// @file Goal and reward mode names: they map to control_t's values and back, and unknown names
/// or values are refused; frame role names.

#include "proto_lcm/modes.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "uvd/control_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::proto {
namespace {

std::string error_of(void (*call)()) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Modes, GoalModeNamesMapToControlValuesAndBack) {
  EXPECT_EQ(goal_mode_names(), (std::vector<std::string>{"budgeted", "distance", "nearest"}));
  EXPECT_EQ(goal_mode_from_name("budgeted"), uvd::control_t::GOAL_MODE_BUDGETED);
  EXPECT_EQ(goal_mode_from_name("distance"), uvd::control_t::GOAL_MODE_DISTANCE);
  EXPECT_EQ(goal_mode_from_name("nearest"), uvd::control_t::GOAL_MODE_NEAREST);
  EXPECT_EQ(goal_mode_from_name(kDefaultModeName), uvd::control_t::GOAL_MODE_DEFAULT);
  for (const std::string& name : goal_mode_names())
    EXPECT_EQ(goal_mode_name(goal_mode_from_name(name)), name);
  EXPECT_EQ(goal_mode_name(uvd::control_t::GOAL_MODE_DEFAULT), "default");
}

TEST(Modes, RewardModeNamesMapToControlValuesAndBack) {
  EXPECT_EQ(reward_mode_names(), (std::vector<std::string>{"uvd", "final-goal"}));
  EXPECT_EQ(reward_mode_from_name("uvd"), uvd::control_t::REWARD_MODE_UVD);
  EXPECT_EQ(reward_mode_from_name("final-goal"), uvd::control_t::REWARD_MODE_FINAL_GOAL);
  EXPECT_EQ(reward_mode_from_name(kDefaultModeName), uvd::control_t::REWARD_MODE_DEFAULT);
  for (const std::string& name : reward_mode_names())
    EXPECT_EQ(reward_mode_name(reward_mode_from_name(name)), name);
  EXPECT_EQ(reward_mode_name(uvd::control_t::REWARD_MODE_DEFAULT), "default");
}

TEST(Modes, UnknownNamesAreRefusedNamingTheAcceptedOnes) {
  EXPECT_EQ(error_of([] { goal_mode_from_name("fastest"); }),
            "goal_mode: 'fastest' is not default|budgeted|distance|nearest");
  EXPECT_EQ(error_of([] { reward_mode_from_name("Uvd"); }),
            "reward_mode: 'Uvd' is not default|uvd|final-goal");
  EXPECT_NE(error_of([] { goal_mode_from_name(""); }), "");
}

TEST(Modes, UnknownValuesAreRefused) {
  EXPECT_EQ(error_of([] { goal_mode_name(4); }), "goal_mode: unknown value 4");
  EXPECT_EQ(error_of([] { goal_mode_name(-1); }), "goal_mode: unknown value -1");
  EXPECT_EQ(error_of([] { reward_mode_name(3); }), "reward_mode: unknown value 3");
}

TEST(Modes, FrameRolesHaveShortNamesAndAnUnknownOneADash) {
  EXPECT_STREQ(frame_role_name(frame_t::ROLE_DEMO), "demo");
  EXPECT_STREQ(frame_role_name(frame_t::ROLE_LIVE), "live");
  EXPECT_STREQ(frame_role_name(frame_t::ROLE_EMBED_ONLY), "embed");
  EXPECT_STREQ(frame_role_name(99), "-");
}

}  // namespace
}  // namespace uvd::proto
