/// @file DemoRecorder: frame order, gaps, drops, and the core decomposition.

#include "daemon/uvdd/demo_recorder.h"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>

#include "daemon/core/synthetic.h"
#include "proto_lcm/error_code.h"

namespace uvd::uvdd {
namespace {

using proto::ErrorCode;

constexpr int kMaxFrames = 1000;

// The code of the ProtocolError `f` throws (fails the test if it throws none).
template <typename F>
std::optional<ErrorCode> code_thrown(F f) {
  try {
    f();
  } catch (const proto::ProtocolError& e) {
    return e.code();
  }
  ADD_FAILURE() << "no ProtocolError was thrown";
  return std::nullopt;
}

TEST(DemoRecorder, SubgoalsAreTheCoreDecompositionOfTheRecordedRows) {
  SyntheticDemoParams params;
  params.num_subtasks = 4;
  params.dim = 16;
  const SyntheticDemo demo = synthetic_demo(params);
  DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
  for (int t = 0; t < demo.embeddings.rows(); ++t)
    EXPECT_FALSE(recorder.add(t, "fp", demo.embeddings.row(t).data(), 16, {}));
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
  DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
  EXPECT_FALSE(recorder.add(0, "fp", e, 2, {}));
  recorder.mark_missing(2, true);  // dropped on a full queue
  const auto gap = recorder.add(4, "fp", e, 2, {});
  ASSERT_TRUE(gap);  // 1 and 3 never arrived; 2 was already known
  EXPECT_EQ(gap->first, 1);
  EXPECT_EQ(gap->last, 3);
  EXPECT_EQ(code_thrown([&] { recorder.add(4, "fp", e, 2, {}); }), ErrorCode::kDemoOutOfOrder);
  EXPECT_EQ(code_thrown([&] { recorder.add(2, "fp", e, 2, {}); }), ErrorCode::kDemoOutOfOrder);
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

TEST(DemoRecorder, IndicesAreBoundedAndAHugeGapCostsNothing) {
  const float e[2] = {1, 2};
  DemoRecorder recorder("d", DecomposeParams{}, std::numeric_limits<int>::max());
  EXPECT_FALSE(recorder.add(0, "fp", e, 2, {}));
  // The largest index the wire allows: one range, not 2^31 entries.
  const auto gap = recorder.add(std::numeric_limits<int>::max() - 1, "fp", e, 2, {});
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->first, 1);
  EXPECT_EQ(gap->last, std::numeric_limits<int>::max() - 2);
  EXPECT_GT(recorder.missing_fraction(), 0.999);

  DemoRecorder bounded("d", DecomposeParams{}, kMaxFrames);
  EXPECT_EQ(code_thrown([&] { bounded.add(kMaxFrames, "fp", e, 2, {}); }), ErrorCode::kDemoTooLong);
  EXPECT_TRUE(bounded.add(kMaxFrames - 4, "fp", e, 2, {}));
  bounded.mark_missing(kMaxFrames + 5, true);                        // refused, not lost
  const auto tail = bounded.close(std::numeric_limits<int>::max());  // capped at kMaxFrames
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->first, kMaxFrames - 3);
  EXPECT_EQ(tail->last, kMaxFrames - 1);
  EXPECT_EQ(bounded.subgoals(true).num_missing, kMaxFrames - 1);
  EXPECT_EQ(bounded.subgoals(true).num_dropped, 0);
  EXPECT_NEAR(bounded.missing_fraction(), (kMaxFrames - 1.0) / kMaxFrames, 1e-12);
}

TEST(DemoRecorder, TheFirstFrameSetsTheEncoderAndOthersAreNeverMixedIn) {
  const float e[3] = {1, 2, 3};
  DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
  EXPECT_FALSE(recorder.add(0, "sender:vit", e, 3, {}));
  EXPECT_EQ(code_thrown([&] { recorder.add(1, "pixel:64x48", e, 3, {}); }),
            ErrorCode::kEncoderMismatch);
  EXPECT_EQ(code_thrown([&] { recorder.add(1, "sender:vit", e, 2, {}); }),
            ErrorCode::kEncoderMismatch);
  EXPECT_FALSE(recorder.add(1, "sender:vit", e, 3, {}));
  const uvd::subgoals_t s = recorder.subgoals(true);
  EXPECT_EQ(s.encoder, "sender:vit");
  EXPECT_EQ(s.dim, 3);
  EXPECT_EQ(s.num_frames, 2);
}

TEST(DemoRecorder, TailUpToTheBoundIsMissing) {
  const float e[2] = {1, 2};
  DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
  EXPECT_FALSE(recorder.add(0, "fp", e, 2, {}));
  const auto tail = recorder.close(std::numeric_limits<int>::max());
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->first, 1);
  EXPECT_EQ(tail->last, kMaxFrames - 1);
}

TEST(DemoRecorder, EmptyDemoHasNoSubgoals) {
  DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
  EXPECT_EQ(code_thrown([&] { recorder.subgoals(true); }), ErrorCode::kEmptyDemo);
}

TEST(DemoRecorder, NonFiniteEmbeddingIsABadEmbeddingNotAnEmptyDemo) {
  for (const float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    DemoRecorder recorder("d", DecomposeParams{}, kMaxFrames);
    const float good[2] = {1, 2};
    const float broken[2] = {0, bad};
    for (int t = 0; t < 40; ++t) recorder.add(t, "fp", t == 25 ? broken : good, 2, {});
    try {
      recorder.subgoals(true);
      ADD_FAILURE() << "frame 25 holds " << bad << " and was decomposed";
    } catch (const proto::ProtocolError& e) {
      EXPECT_EQ(e.code(), ErrorCode::kBadEmbedding) << e.what();
      EXPECT_NE(std::string(e.what()).find("frame 25"), std::string::npos) << e.what();
    }
  }
}

TEST(DemoRecorder, BadParametersAreRefusedWhenRecordingStarts) {
  DecomposeParams params;
  params.gamma = 0;
  EXPECT_THROW(DemoRecorder("d", params, kMaxFrames), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::uvdd
