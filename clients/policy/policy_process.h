#pragma once
/// @file The learned policy as a process on the bus (`uvd-policy run`): it answers each
/// sim_observation_t of its stream with a sim_action_t, seeing only what a real robot's policy
/// would: the camera image (embedded in-process by the model's encoder), the proprioception and
/// the goal uvdd names for that frame (goal_t.next_goal_index of the task it follows). The task's
/// subgoal embeddings come over the bus (Client::fetch_task_subgoals), once per task. The
/// simulator's privileged state (qpos, seed, task order, grasped part, completion) travels on
/// another channel (SIM_STATE, sim_state_t) that it never subscribes to.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/policy_step.h"
#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "uvd/goal_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/subgoals_t.hpp"

namespace uvd::policy {

/// The subgoal embeddings and budgets of a task's final subgoals_t. Throws std::invalid_argument
/// naming the field: an encoder fingerprint other than `model_fingerprint` (both named), a list
/// that is not final or not stored, no subgoals, or sizes that do not add up.
RelayGoals task_goals(const uvd::subgoals_t& subgoals, const std::string& model_fingerprint);

/// What the policy process is told.
struct PolicyProcessOptions {
  std::string stream = "sim0";                   ///< The stream it answers.
  std::string prefix = proto::kDefaultPrefix;    ///< uvdd's channel prefix.
  std::chrono::milliseconds goal_timeout{3000};  ///< Wait for a frame's goal or a task.
  bool quiet = false;                            ///< Only errors and the summary.
};

/// Answers observations on a bus. Not thread-safe: poll() from one thread.
class PolicyProcess {
 public:
  /// Subscribes to the observation and goal channels of `options.prefix` (never the sim's
  /// state). `encoder` must be the one `model` was loaded with (load_policy_model checks the
  /// fingerprint). Throws std::invalid_argument if the policy does not fit the encoder or
  /// sim_action_t.
  PolicyProcess(bus::Bus& bus, encode::Encoder& encoder, PolicyModel& model,
                PolicyProcessOptions options);
  ~PolicyProcess();
  PolicyProcess(const PolicyProcess&) = delete;
  PolicyProcess& operator=(const PolicyProcess&) = delete;

  /// Handles the bus for up to `timeout_ms`, then answers every observation that arrived. An
  /// observation that cannot be answered (bad image, no goal in time, task refused) is printed
  /// on stderr and counted; nothing throws out of here except a failing transport.
  void poll(int timeout_ms);

  /// Actions published.
  std::int64_t answered() const { return answered_; }
  /// Observations that could not be answered.
  std::int64_t errors() const { return errors_; }
  /// Per answered observation: milliseconds from receiving it to publishing the action.
  const std::vector<double>& latencies_ms() const { return latencies_ms_; }

 private:
  struct Pending {
    uvd::sim_observation_t observation;
    std::int64_t recv_ns = 0;
  };
  /// A task's subgoals, or why they cannot be used (fetched once).
  struct TaskGoals {
    Embeddings subgoals;
    std::string refusal;
  };

  void on_observation(const uvd::sim_observation_t& observation, const bus::Received& where);
  void on_goal(const uvd::goal_t& goal);
  void answer(const Pending& pending);
  uvd::goal_t wait_goal(const std::string& episode, int step);
  const Embeddings& subgoals_of(const std::string& task_id);
  /// Prints an error on stderr (the caller counts it).
  void report(const std::string& what);

  bus::Bus& bus_;
  PolicyProcessOptions options_;
  proto::Channels channels_;
  std::string model_fingerprint_;
  PolicyStep step_;
  client::Client client_;
  std::deque<Pending> pending_;
  std::map<std::pair<std::string, int>, uvd::goal_t> goals_;  // (episode, frame) of the stream
  std::deque<std::pair<std::string, int>> goal_order_;        // oldest first, to bound goals_
  std::map<std::string, TaskGoals> tasks_;
  std::string episode_;  // the rollout answered last
  std::int64_t answered_ = 0;
  std::int64_t errors_ = 0;
  std::vector<double> latencies_ms_;
  bus::Subscription observations_;  // last: dropped before the state its handler feeds
};

}  // namespace uvd::policy
