#include "clients/policy/policy_step.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "proto_lcm/image_codec.h"

namespace uvd::policy {

int conditioning_goal(int next_goal_index, int num_goals) {
  if (num_goals < 1) throw std::invalid_argument("num_goals: no subgoals to condition on");
  if (next_goal_index < 0) {
    throw std::invalid_argument("next_goal_index: " + std::to_string(next_goal_index) +
                                " is negative");
  }
  return std::min(next_goal_index, num_goals - 1);
}

PolicyStep::PolicyStep(encode::Encoder& encoder, Policy& policy)
    : encoder_(encoder), policy_(policy) {
  const PolicyDims& d = policy_.dims();
  if (d.embedding_dim != encoder_.dim()) {
    throw std::invalid_argument("policy: embedding_dim " + std::to_string(d.embedding_dim) +
                                " != encoder '" + encoder_.name() + "' dim " +
                                std::to_string(encoder_.dim()));
  }
  if (d.action_dim != proto::kActionSize) {
    throw std::invalid_argument("policy: action_dim " + std::to_string(d.action_dim) +
                                " != sim_action_t's " + std::to_string(proto::kActionSize));
  }
}

Embedding PolicyStep::embed(const uvd::image_data_t& image) {
  return encoder_.encode_one(proto::decode(image));
}

StepAction PolicyStep::act(const Embedding& observation,
                           const Eigen::Ref<const Eigen::VectorXf>& proprio,
                           const Embeddings& subgoals, int next_goal_index) {
  StepAction out;
  out.goal_index = conditioning_goal(next_goal_index, static_cast<int>(subgoals.rows()));
  const auto start = std::chrono::steady_clock::now();
  const Eigen::VectorXf action =
      policy_.act(observation, subgoals.row(out.goal_index).transpose(), proprio);
  out.policy_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::copy(action.data(), action.data() + out.action.size(), out.action.begin());
  return out;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * (values.size() - 1))];
}

}  // namespace uvd::policy
