/// @file PolicyStep, the step the policy process and the in-process evaluator share: the wire
/// image, the subgoal it conditions on, and the checks of the policy's sizes.

#include "clients/policy/policy_step.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "daemon/encode/encoder.h"
#include "proto_lcm/image_codec.h"

namespace uvd::policy {
namespace {

TEST(PolicyStep, ConditionsOnTheRelaysNextGoalAndTheLastOneWhenDone) {
  EXPECT_EQ(conditioning_goal(0, 3), 0);
  EXPECT_EQ(conditioning_goal(2, 3), 2);
  EXPECT_EQ(conditioning_goal(3, 3), 2);  // the relay passed the last subgoal
  EXPECT_THROW(conditioning_goal(-1, 3), std::invalid_argument);
  EXPECT_THROW(conditioning_goal(0, 0), std::invalid_argument);

  auto encoder = encode::make_encoder("pixel");
  Policy policy({encoder->dim(), 8, 4}, 1);
  PolicyStep step(*encoder, policy);
  const Embeddings subgoals = Embeddings::Random(3, encoder->dim());
  const Embedding o = Embedding::Random(encoder->dim());
  const Eigen::VectorXf proprio = Eigen::VectorXf::Random(8);
  const StepAction second = step.act(o, proprio, subgoals, 1);
  EXPECT_EQ(second.goal_index, 1);
  const Eigen::VectorXf expected = policy.act(o, subgoals.row(1).transpose(), proprio);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(second.action[i], expected[i]);
  const StepAction done = step.act(o, proprio, subgoals, 3);
  EXPECT_EQ(done.goal_index, 2);
  EXPECT_NE(done.action, step.act(o, proprio, subgoals, 0).action);  // the goal matters
}

TEST(PolicyStep, EmbedsTheImageAsTheWireCarriesIt) {
  auto encoder = encode::make_encoder("pixel");
  Policy policy({encoder->dim(), 8, 4}, 1);
  PolicyStep step(*encoder, policy);
  cv::Mat rgb(96, 128, CV_8UC3);
  cv::randu(rgb, 0, 255);
  const uvd::image_data_t image = proto::wire_image(rgb);
  EXPECT_EQ(image.encoding, uvd::image_data_t::ENCODING_JPEG);
  const Embedding received = step.embed(image);
  EXPECT_TRUE(received.isApprox(encoder->encode_one(proto::decode(image))));
  // JPEG is lossy: the wire image embeds differently from the rendered one.
  EXPECT_FALSE(received.isApprox(encoder->encode_one(rgb), 1e-6f));
}

TEST(PolicyStep, RefusesAPolicyThatDoesNotFitTheEncoderOrTheKitchen) {
  auto encoder = encode::make_encoder("pixel");
  Policy wide({encoder->dim() + 1, 8, 4}, 1);
  try {
    PolicyStep step(*encoder, wide);
    FAIL() << "policy of another embedding size accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("embedding_dim"), std::string::npos) << e.what();
  }
  Policy five({encoder->dim(), 8, 5}, 1);
  EXPECT_THROW(PolicyStep(*encoder, five), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::policy
