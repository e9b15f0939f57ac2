#pragma once
/// @file One step of the learned policy as a robot would run it, shared by the policy process on
/// the bus (`uvd-policy run`) and the in-process evaluator (rollout_policy): the camera image as
/// it travels on the wire, embedded by the frozen encoder, and the action conditioned on the
/// subgoal the goal relay names. Both paths call this code, so they take the same actions.

#include <array>
#include <opencv2/core.hpp>

#include "clients/policy/policy.h"
#include "daemon/core/embeddings.h"
#include "daemon/encode/encoder.h"
#include "sim/kitchen_env.h"
#include "uvd/image_data_t.hpp"

namespace uvd::policy {

/// An action of the kitchen (dx, dy, dz, gripper), as sim_action_t carries it.
using ActionValues = std::array<float, sim::Action::kSize>;

/// What the policy did on one observation.
struct StepAction {
  ActionValues action{};  ///< The action taken.
  int goal_index = 0;     ///< The subgoal it was conditioned on.
  double policy_ms = 0;   ///< Time of the forward pass.
};

/// The camera image as the sim sends it in sim_observation_t and to uvdd (frame_t): JPEG at the
/// wire codec's default quality (proto::encode, as `uvd-sim rollout` and Client::send_frame).
uvd::image_data_t wire_image(const cv::Mat& rgb);

/// The subgoal to condition on when the relay says `next_goal_index` (== num_goals once done):
/// min(next_goal_index, num_goals - 1). Throws std::invalid_argument naming the field for a
/// negative index or no goals.
int conditioning_goal(int next_goal_index, int num_goals);

/// The encoder and policy of one process, applied to one observation at a time.
class PolicyStep {
 public:
  /// Throws std::invalid_argument if the policy's sizes do not fit the encoder or the kitchen
  /// (embedding dimension, action size).
  PolicyStep(encode::Encoder& encoder, Policy& policy);

  /// Embedding of a camera image received on the wire, decoded with the wire decoder uvdd uses
  /// (proto::decode). Throws proto::DecodeError for a bad image.
  Embedding embed(const uvd::image_data_t& image);

  /// The action for observation embedding `observation` and proprioception `proprio`,
  /// conditioned on subgoal conditioning_goal(next_goal_index, rows) of `subgoals` (K x D).
  /// Throws std::invalid_argument naming the input whose size does not match.
  StepAction act(const Embedding& observation, const Eigen::Ref<const Eigen::VectorXf>& proprio,
                 const Embeddings& subgoals, int next_goal_index);

 private:
  encode::Encoder& encoder_;
  Policy& policy_;
};

}  // namespace uvd::policy
