/// @file Tests of exact nearest-neighbour goal retrieval against a direct search.

#include "daemon/core/retrieval.h"

#include <gtest/gtest.h>

#include <random>

namespace uvd {
namespace {

TEST(NearestGoalIndex, BatchedQueriesMatchADirectSearch) {
  std::mt19937 rng(1);
  std::normal_distribution<float> normal;
  Embeddings frames(300, 24);
  for (int k = 0; k < frames.size(); ++k) frames.data()[k] = normal(rng);
  std::vector<int> labels(300);
  for (int i = 0; i < 300; ++i) labels[i] = i / 50;
  const NearestGoalIndex index(frames, labels);
  Embeddings queries(40, 24);
  for (int k = 0; k < queries.size(); ++k) queries.data()[k] = normal(rng);
  const auto answers = index.query(queries);
  ASSERT_EQ(answers.size(), 40u);
  for (int q = 0; q < 40; ++q) {
    Eigen::Index best;
    const float d2 = (frames.rowwise() - queries.row(q)).rowwise().squaredNorm().minCoeff(&best);
    EXPECT_EQ(answers[q].frame, best);
    EXPECT_EQ(answers[q].subgoal, labels[best]);
    EXPECT_NEAR(answers[q].distance, std::sqrt(d2), 1e-4);
  }
}

TEST(NearestGoalIndex, ExactMatchAndTiesGoToTheLowerRow) {
  Embeddings frames(3, 1);
  frames << 0, 2, 2;
  const NearestGoalIndex index(frames, {7, 8, 9});
  const NearestFrame hit = index.query_one(Embedding::Constant(1, 2.0f));
  EXPECT_EQ(hit.frame, 1);
  EXPECT_EQ(hit.subgoal, 8);
  EXPECT_DOUBLE_EQ(hit.distance, 0.0);
}

TEST(NearestGoalIndex, RejectsMismatchedInput) {
  EXPECT_THROW(NearestGoalIndex(Embeddings::Zero(3, 2), {1, 2}), std::invalid_argument);
  const NearestGoalIndex index(Embeddings::Zero(3, 2), {1, 2, 3});
  EXPECT_THROW(index.query_one(Embedding::Zero(5)), std::invalid_argument);
}

}  // namespace
}  // namespace uvd
