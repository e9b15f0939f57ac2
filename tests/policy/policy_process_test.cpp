/// @file What the policy process accepts from uvdd: a task's final subgoals_t becomes the
/// relay's goals only if its encoder fingerprint is the model's.

#include "clients/policy/policy_process.h"

#include <gtest/gtest.h>

namespace uvd::policy {
namespace {

uvd::subgoals_t task_list(const std::string& fingerprint) {
  uvd::subgoals_t s{};
  s.episode = "demo-1";
  s.is_final = true;
  s.stored = true;
  s.encoder = fingerprint;
  s.dim = 3;
  s.num_subgoals = 2;
  s.subgoals = {10, 25};
  s.subgoal_frames = {10, 25};
  s.budgets = {11, 15};
  s.embeddings = {{1, 2, 3}, {4, 5, 6}};
  return s;
}

TEST(TaskGoals, TakesTheEmbeddingsAndBudgetsOfAListOfTheModelsEncoder) {
  const RelayGoals goals = task_goals(task_list("00000000000000aa"), "00000000000000aa");
  ASSERT_EQ(goals.subgoals.rows(), 2);
  ASSERT_EQ(goals.subgoals.cols(), 3);
  EXPECT_EQ(goals.subgoals(1, 2), 6.0f);
  EXPECT_EQ(goals.budgets, (std::vector<int>{11, 15}));
}

TEST(TaskGoals, RefusesSubgoalsOfAnotherEncoderNamingTheFieldAndBothFingerprints) {
  try {
    task_goals(task_list("00000000000000bb"), "00000000000000aa");
    FAIL() << "subgoals of another encoder accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("subgoals_t.encoder"), std::string::npos) << what;
    EXPECT_NE(what.find("00000000000000bb"), std::string::npos) << what;
    EXPECT_NE(what.find("00000000000000aa"), std::string::npos) << what;
  }
}

TEST(TaskGoals, RefusesAProvisionalOrMalformedList) {
  uvd::subgoals_t provisional = task_list("aa");
  provisional.is_final = false;
  EXPECT_THROW(task_goals(provisional, "aa"), std::invalid_argument);
  uvd::subgoals_t short_row = task_list("aa");
  short_row.embeddings[1].pop_back();
  EXPECT_THROW(task_goals(short_row, "aa"), std::invalid_argument);
  uvd::subgoals_t no_budgets = task_list("aa");
  no_budgets.budgets.clear();
  EXPECT_THROW(task_goals(no_budgets, "aa"), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::policy
