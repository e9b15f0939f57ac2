#include "clients/policy/policy_process.h"

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "proto_lcm/sim_action.h"
#include "uvd/sim_action_t.hpp"

namespace uvd::policy {
namespace {

using Clock = std::chrono::steady_clock;

/// Observations waiting for an answer at most (older ones are dropped and counted).
constexpr std::size_t kMaxPending = 64;
/// Goals kept for observations that have not arrived yet.
constexpr std::size_t kMaxGoals = 1024;

}  // namespace

RelayGoals task_goals(const uvd::subgoals_t& s, const std::string& model_fingerprint) {
  const std::string what = "subgoals of task '" + s.episode + "': ";
  if (s.encoder != model_fingerprint) {
    throw std::invalid_argument(what + "subgoals_t.encoder is fingerprint " + s.encoder +
                                ", but the model was trained with encoder fingerprint " +
                                model_fingerprint + "; embeddings would not be comparable");
  }
  if (!s.is_final || !s.stored) {
    throw std::invalid_argument(what + "subgoals_t.is_final/stored: not a stored task's list");
  }
  if (s.num_subgoals < 1) throw std::invalid_argument(what + "subgoals_t.num_subgoals: none");
  if (static_cast<int>(s.embeddings.size()) != s.num_subgoals ||
      static_cast<int>(s.budgets.size()) != s.num_subgoals) {
    throw std::invalid_argument(what + "subgoals_t.embeddings/budgets: not num_subgoals rows");
  }
  RelayGoals goals;
  goals.subgoals.resize(s.num_subgoals, s.dim);
  for (int k = 0; k < s.num_subgoals; ++k) {
    if (static_cast<int>(s.embeddings[k].size()) != s.dim) {
      throw std::invalid_argument(what + "subgoals_t.embeddings[" + std::to_string(k) +
                                  "]: not dim entries");
    }
    for (int j = 0; j < s.dim; ++j) goals.subgoals(k, j) = s.embeddings[k][j];
  }
  goals.budgets = s.budgets;
  return goals;
}

PolicyProcess::PolicyProcess(bus::Bus& bus, encode::Encoder& encoder, PolicyModel& model,
                             PolicyProcessOptions options)
    : bus_(bus),
      options_(std::move(options)),
      channels_(options_.prefix),
      model_fingerprint_(model.card.encoder_fingerprint),
      step_(encoder, model.policy),
      client_(bus, options_.prefix) {
  client_.on_goal([this](const uvd::goal_t& goal) { on_goal(goal); });
  observations_ = bus_.subscribe(channels_.observation, &PolicyProcess::on_observation, this, 100);
}

PolicyProcess::~PolicyProcess() = default;

void PolicyProcess::on_observation(const uvd::sim_observation_t& observation,
                                   const bus::Received& where) {
  if (observation.stream != options_.stream) return;
  if (pending_.size() >= kMaxPending) {
    pending_.pop_front();
    ++errors_;
    report("observations: more than " + std::to_string(kMaxPending) +
           " waiting, dropped the oldest");
  }
  pending_.push_back(Pending{observation, where.recv_ns});
}

void PolicyProcess::on_goal(const uvd::goal_t& goal) {
  if (goal.stream != options_.stream) return;
  const auto key = std::make_pair(goal.episode, goal.frame_index);
  if (goals_.emplace(key, goal).second) goal_order_.push_back(key);
  while (goal_order_.size() > kMaxGoals) {
    goals_.erase(goal_order_.front());
    goal_order_.pop_front();
  }
}

void PolicyProcess::poll(int timeout_ms) {
  bus_.handle(timeout_ms);
  while (!pending_.empty()) {
    const Pending pending = std::move(pending_.front());
    pending_.pop_front();
    try {
      answer(pending);
    } catch (const std::exception& e) {
      ++errors_;
      report(fmt::format("observation {}/{} step {}: {}", pending.observation.stream,
                         pending.observation.episode, pending.observation.step, e.what()));
    }
  }
}

uvd::goal_t PolicyProcess::wait_goal(const std::string& episode, int step) {
  const auto key = std::make_pair(episode, step);
  const auto deadline = Clock::now() + options_.goal_timeout;
  while (!goals_.count(key)) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      throw std::runtime_error("goal_t: none from uvdd for frame " + std::to_string(step) +
                               " within " + std::to_string(options_.goal_timeout.count()) +
                               " ms (is the stream following a task?)");
    }
    bus_.handle(static_cast<int>(left.count()));
  }
  return goals_.at(key);
}

const Embeddings& PolicyProcess::subgoals_of(const std::string& task_id) {
  if (task_id.empty()) {
    throw std::invalid_argument(
        "goal_t.task_id: empty (the stream follows inline subgoal images; the policy needs a "
        "stored task to fetch its subgoal embeddings)");
  }
  auto it = tasks_.find(task_id);
  if (it == tasks_.end()) {
    TaskGoals goals;
    try {
      goals.subgoals = task_goals(client_.fetch_task_subgoals(task_id, options_.goal_timeout),
                                  model_fingerprint_)
                           .subgoals;
      if (!options_.quiet) {
        std::printf("policy: task '%s': %d subgoal embeddings from uvdd\n", task_id.c_str(),
                    static_cast<int>(goals.subgoals.rows()));
      }
    } catch (const client::ClientError& e) {
      throw std::runtime_error("task '" + task_id + "': " + e.what());  // retried next time
    } catch (const std::invalid_argument& e) {
      goals.refusal = e.what();  // the same answer every time: asked once
    }
    it = tasks_.emplace(task_id, std::move(goals)).first;
  }
  if (!it->second.refusal.empty()) throw std::invalid_argument(it->second.refusal);
  return it->second.subgoals;
}

void PolicyProcess::answer(const Pending& pending) {
  // The observation holds only the camera image and the proprioception (no privileged state).
  const uvd::sim_observation_t& obs = pending.observation;
  if (obs.num_proprio != static_cast<int>(obs.proprio.size())) {
    throw std::invalid_argument("sim_observation_t.num_proprio: does not match proprio");
  }
  if (obs.episode != episode_) {
    episode_ = obs.episode;
    if (!options_.quiet) std::printf("policy: new rollout '%s'\n", episode_.c_str());
  }
  const Embedding observation = step_.embed(obs.image);
  const uvd::goal_t goal = wait_goal(obs.episode, obs.step);
  const Embeddings& subgoals = subgoals_of(goal.task_id);
  if (goal.num_goals != subgoals.rows()) {
    throw std::invalid_argument("goal_t.num_goals: " + std::to_string(goal.num_goals) +
                                ", but task '" + goal.task_id + "' has " +
                                std::to_string(subgoals.rows()) + " subgoals");
  }
  const Eigen::Map<const Eigen::VectorXf> proprio(obs.proprio.data(), obs.num_proprio);
  const StepAction action = step_.act(observation, proprio, subgoals, goal.next_goal_index);

  uvd::sim_action_t out;
  out.utime = bus::now_utime();
  out.stream = obs.stream;
  out.episode = obs.episode;
  out.step = obs.step;
  proto::set_action_values(out, action.action);
  out.goal_index = action.goal_index;
  bus_.publish(channels_.action, out);
  latencies_ms_.push_back(static_cast<double>(bus::steady_ns() - pending.recv_ns) / 1e6);
  ++answered_;
  goals_.erase(std::make_pair(obs.episode, obs.step));
}

void PolicyProcess::report(const std::string& what) {
  std::cerr << "policy: error: " << what << "\n";
}

}  // namespace uvd::policy
