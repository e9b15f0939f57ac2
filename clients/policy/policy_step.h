#pragma once
/// @file One step of the learned policy as a robot would run it, shared by the policy process on
/// the bus (`uvd-policy run`) and the in-process evaluator (rollout_policy): the camera image as
/// it travels on the wire, embedded by the frozen encoder, and the action conditioned on the
/// subgoal the goal relay names. Both paths call this code, so they take the same actions.

#include <vector>

#include "clients/policy/policy.h"
#include "daemon/core/embeddings.h"
#include "daemon/encode/encoder.h"
#include "proto_lcm/sim_action.h"
#include "uvd/image_data_t.hpp"

namespace uvd::policy {

/// An action of the kitchen (dx, dy, dz, gripper), as sim_action_t carries it.
using ActionValues = proto::ActionValues;

/// The goals a rollout is conditioned on: a demonstration's subgoal embeddings and budgets.
struct RelayGoals {
  Embeddings subgoals;       ///< K x D.
  std::vector<int> budgets;  ///< K entries (core::budgets of the subgoal frames).
};

/// What the policy did on one observation.
struct StepAction {
  ActionValues action{};  ///< The action taken.
  int goal_index = 0;     ///< The subgoal it was conditioned on.
  double policy_ms = 0;   ///< Time of the forward pass.
};

/// The subgoal to condition on when the relay says `next_goal_index` (== num_goals once done):
/// min(next_goal_index, num_goals - 1). Throws std::invalid_argument naming the field for a
/// negative index or no goals.
int conditioning_goal(int next_goal_index, int num_goals);

/// The encoder and policy of one process, applied to one observation at a time.
class PolicyStep {
 public:
  /// Throws std::invalid_argument if the policy's sizes do not fit the encoder or the wire's
  /// action (embedding dimension, proto::kActionSize).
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

/// The q-quantile (0..1, nearest rank below) of `values` (timings per action); 0 for none.
double percentile(std::vector<double> values, double q);

}  // namespace uvd::policy
