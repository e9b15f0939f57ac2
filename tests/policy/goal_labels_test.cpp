/// @file Goal labels from the core's decomposition and baselines (goal_labels).

#include "clients/policy/goal_labels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"
#include "tests/policy/synthetic_demo.h"

namespace uvd::policy {
namespace {

using testing::synthetic_demo;

TEST(GoalLabels, ParseEveryMethodAndRejectBadOnes) {
  for (const std::string name : {"final", "uvd", "uniform:15", "random", "oracle"}) {
    EXPECT_EQ(parse_label_method(name, "--labels").name(), name);
  }
  for (const std::string bad : {"", "uvd2", "uniform", "uniform:", "uniform:0", "uniform:3x"}) {
    try {
      parse_label_method(bad, "--labels");
      FAIL() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--labels"), std::string::npos) << e.what();
    }
  }
}

TEST(GoalLabels, EachMethodLabelsEveryFrameWithAGoalAtOrAfterIt) {
  const EmbeddedEpisode demo = synthetic_demo(120, 7);
  const DecomposeParams params;
  const int last = demo.size() - 1;
  // final: the last frame everywhere.
  for (int g : goal_frames(demo, {LabelKind::kFinal, 0}, params, 0)) EXPECT_EQ(g, last);
  // uvd: the core's decomposition, relabeled by the core.
  const std::vector<int> subgoals = decompose(demo.embeddings, params);
  const std::vector<int> index = relabel(subgoals, demo.size());
  const std::vector<int> uvd = goal_frames(demo, {LabelKind::kUvd, 0}, params, 0);
  ASSERT_GT(subgoals.size(), 1u);
  for (int t = 0; t < demo.size(); ++t) EXPECT_EQ(uvd[t], subgoals[index[t]]) << t;
  // uniform:W: within W frames after t (the last frame at the end).
  const std::vector<int> uniform = goal_frames(demo, {LabelKind::kUniform, 10}, params, 3);
  for (int t = 0; t < demo.size(); ++t) {
    EXPECT_GT(uniform[t], std::min(t, last - 1)) << t;
    EXPECT_LE(uniform[t], std::min(t + 10, last)) << t;
  }
  // random: 3-5 frames plus the last, seeded.
  const std::vector<int> random = demo_subgoals(demo, {LabelKind::kRandom, 0}, params, 5);
  EXPECT_GE(random.size(), 4u);
  EXPECT_LE(random.size(), 6u);
  EXPECT_EQ(random.back(), last);
  EXPECT_EQ(random, demo_subgoals(demo, {LabelKind::kRandom, 0}, params, 5));
  // oracle: the ground-truth completions plus the last frame.
  EXPECT_EQ(demo_subgoals(demo, {LabelKind::kOracle, 0}, params, 0),
            (std::vector<int>{40, 80, last}));
  for (const LabelKind kind : {LabelKind::kRandom, LabelKind::kOracle}) {
    const std::vector<int> goals = goal_frames(demo, {kind, 0}, params, 5);
    for (int t = 0; t < demo.size(); ++t) EXPECT_GE(goals[t], t);
  }
}

}  // namespace
}  // namespace uvd::policy
