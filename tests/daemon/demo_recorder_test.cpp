/// @file DemoRecorder: frame order, gaps, drops, and the core decomposition.

#include "daemon/uvdd/demo_recorder.h"

#include <gtest/gtest.h>

#include "daemon/core/synthetic.h"

namespace uvd::uvdd {
namespace {

TEST(DemoRecorder, SubgoalsAreTheCoreDecompositionOfTheRecordedRows) {
  SyntheticDemoParams params;
  params.num_subtasks = 4;
  params.dim = 16;
  const SyntheticDemo demo = synthetic_demo(params);
  DemoRecorder recorder("d", "fp", 16, DecomposeParams{});
  for (int t = 0; t < demo.embeddings.rows(); ++t)
    EXPECT_FALSE(recorder.add(t, demo.embeddings.row(t).data(), {}));
  const uvd::subgoals_t s = recorder.subgoals(true);
  const std::vector<int> expected = decompose(demo.embeddings, DecomposeParams{});
  EXPECT_GE(expected.size(), 3u);
  EXPECT_EQ(s.subgoals, expected);
  EXPECT_EQ(s.subgoal_frames, expected);
  EXPECT_EQ(s.budgets, budgets(expected));
  EXPECT_EQ(s.num_missing, 0);
  ASSERT_EQ(static_cast<int>(s.embeddings.size()), s.num_subgoals);
  EXPECT_FLOAT_EQ(s.embeddings[0][3], demo.embeddings(expected[0], 3));
  const uvd::task_t task = recorder.task(s, 5);
  EXPECT_EQ(task.labels, relabel(expected, static_cast<int>(demo.embeddings.rows())));
}

TEST(DemoRecorder, GapsDropsAndTailAreReportedOnce) {
  const float e[2] = {1, 2};
  DemoRecorder recorder("d", "fp", 2, DecomposeParams{});
  EXPECT_FALSE(recorder.add(0, e, {}));
  recorder.mark_missing(2, true);  // dropped on a full queue
  const auto gap = recorder.add(4, e, {});
  ASSERT_TRUE(gap);  // 1 and 3 never arrived; 2 was already known
  EXPECT_EQ(gap->first, 1);
  EXPECT_EQ(gap->last, 3);
  EXPECT_THROW(recorder.add(4, e, {}), std::invalid_argument);
  EXPECT_THROW(recorder.add(2, e, {}), std::invalid_argument);
  const auto tail = recorder.close(8);
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->first, 5);
  EXPECT_EQ(tail->last, 7);
  const uvd::subgoals_t s = recorder.subgoals(true);
  EXPECT_EQ(s.missing_frames, (std::vector<int>{1, 2, 3, 5, 6, 7}));
  EXPECT_EQ(s.num_dropped, 1);
  EXPECT_EQ(s.num_frames, 2);
  EXPECT_EQ(s.subgoal_frames.back(), 4);
}

TEST(DemoRecorder, EmptyDemoHasNoSubgoals) {
  DemoRecorder recorder("d", "fp", 2, DecomposeParams{});
  EXPECT_THROW(recorder.subgoals(true), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::uvdd
