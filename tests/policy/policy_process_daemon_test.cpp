/// @file The policy process against a real uvdd in-process (memq://): it answers each
/// observation with the action PolicyStep gives for uvdd's goal of that frame and the task's
/// subgoals fetched over the bus, is not moved by the sim's privileged state (published beside
/// each observation on SIM_STATE, which it does not subscribe to), and keeps serving after an
/// observation it cannot answer.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "clients/policy/policy_process.h"
#include "proto_lcm/image_codec.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_state_t.hpp"

namespace uvd::policy {
namespace {

using client::Encoding;
using client::Role;
using uvdd::testing::Harness;

constexpr int kFrames = 120;
constexpr int kProprio = 8;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, 40, 160, 120); }

Eigen::VectorXf proprio_at(int t) {
  Eigen::VectorXf p(kProprio);
  for (int i = 0; i < kProprio; ++i) p[i] = 0.01f * static_cast<float>(t + i);
  return p;
}

/// What a rollout would publish for step t as the observation.
uvd::sim_observation_t observation(const std::string& episode, int t) {
  uvd::sim_observation_t obs{};
  obs.stream = "sim0";
  obs.episode = episode;
  obs.step = t;
  obs.image = proto::wire_image(scene(t));
  const Eigen::VectorXf p = proprio_at(t);
  obs.proprio.assign(p.data(), p.data() + p.size());
  obs.num_proprio = kProprio;
  return obs;
}

/// ... and as the privileged state of that step, varied by `privileged`.
uvd::sim_state_t state(const std::string& episode, int t, int privileged) {
  uvd::sim_state_t st{};
  st.stream = "sim0";
  st.episode = episode;
  st.step = t;
  st.seed = 1000 * privileged + t;
  st.task_order = privileged ? "kettle,microwave" : "microwave";
  st.qpos.assign(30, 0.1 * privileged);
  st.nq = 30;
  st.grasped = static_cast<std::int8_t>(privileged ? 2 : -1);
  st.completed = {privileged != 0};
  st.num_subtasks = 1;
  return st;
}

struct Fixture {
  Harness h{"policy_process"};
  PolicyModel model{Policy({h.encoder->dim(), kProprio, 4}, 7), {}};
  std::unique_ptr<PolicyProcess> process;
  std::map<std::pair<std::string, int>, uvd::sim_action_t> actions;
  std::map<std::pair<std::string, int>, uvd::goal_t> goals;
  bus::Subscription action_sub;

  Fixture() {
    model.card.encoder = h.encoder->name();
    model.card.encoder_fingerprint = h.encoder->fingerprint();
    PolicyProcessOptions options;
    options.quiet = true;
    process = std::make_unique<PolicyProcess>(*h.bus, *h.encoder, model, options);
    action_sub = h.bus->subscribe<uvd::sim_action_t>(
        proto::Channels().action, [this](const uvd::sim_action_t& a, const bus::Received&) {
          actions[{a.episode, a.step}] = a;
        });
    h.client->on_goal([this](const uvd::goal_t& g) { goals[{g.episode, g.frame_index}] = g; });
  }

  void record_and_follow() {
    h.client->begin_demo("cam0", "demo-1");
    for (int t = 0; t < kFrames; ++t)
      h.client->send_frame("cam0", "demo-1", t, Role::kDemo, scene(t), Encoding::kJpeg);
    h.client->end_demo("cam0", "demo-1", kFrames);
    ASSERT_TRUE(h.client->wait_final_subgoals("cam0", "demo-1").stored);
    h.client->follow_task("sim0", "demo-1");
  }

  /// Sends the live frame, the privileged state and the observation of step t, as `uvd-sim
  /// rollout` does; true once its action arrived.
  bool step(const std::string& episode, int t, int privileged) {
    h.client->send_frame("sim0", episode, t, Role::kLive, scene(t));
    h.bus->publish(proto::Channels().state, state(episode, t, privileged));
    h.bus->publish(proto::Channels().observation, observation(episode, t));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!actions.count({episode, t}) && std::chrono::steady_clock::now() < deadline)
      process->poll(5);
    return actions.count({episode, t}) != 0;
  }
};

TEST(PolicyProcess, ActsOnUvddsGoalAndTheTasksSubgoalsAndIgnoresThePrivilegedState) {
  Fixture f;
  f.record_and_follow();
  const RelayGoals task =
      task_goals(f.h.client->fetch_task_subgoals("demo-1"), f.h.encoder->fingerprint());
  ASSERT_GE(task.subgoals.rows(), 2);
  PolicyStep reference(*f.h.encoder, f.model.policy);
  int switched = 0;
  // Two rollouts, one after the other (uvdd's relay restarts with each), alike but for the
  // privileged state on SIM_STATE.
  for (int t = 0; t < kFrames; ++t) ASSERT_TRUE(f.step("r1", t, 0)) << "no action for step " << t;
  for (int t = 0; t < kFrames; ++t) ASSERT_TRUE(f.step("r2", t, 1)) << "no action for step " << t;
  for (int t = 0; t < kFrames; ++t) {
    const uvd::goal_t& goal = f.goals.at({"r1", t});
    switched += goal.switched ? 1 : 0;
    const StepAction expected = reference.act(reference.embed(proto::wire_image(scene(t))),
                                              proprio_at(t), task.subgoals, goal.next_goal_index);
    const uvd::sim_action_t& a = f.actions.at({"r1", t});
    const uvd::sim_action_t& b = f.actions.at({"r2", t});
    EXPECT_EQ(a.goal_index, expected.goal_index) << t;
    EXPECT_EQ(a.dx, expected.action[0]) << t;
    EXPECT_EQ(a.gripper, expected.action[3]) << t;
    // Other seed, task order, qpos, grasped part and completion flags: the same action.
    EXPECT_EQ(b.goal_index, a.goal_index) << t;
    EXPECT_EQ(b.dx, a.dx) << t;
    EXPECT_EQ(b.dy, a.dy) << t;
    EXPECT_EQ(b.dz, a.dz) << t;
    EXPECT_EQ(b.gripper, a.gripper) << t;
  }
  EXPECT_GE(switched, 1) << "the relay never switched: the goal index was not exercised";
  EXPECT_EQ(f.process->answered(), 2 * kFrames);
  EXPECT_EQ(f.process->errors(), 0);
  EXPECT_EQ(f.process->latencies_ms().size(), static_cast<std::size_t>(2 * kFrames));
}

TEST(PolicyProcess, CountsAnObservationItCannotAnswerAndKeepsServing) {
  Fixture f;
  f.record_and_follow();
  uvd::sim_observation_t bad = observation("r3", 0);
  bad.image.data = {1, 2, 3};
  bad.image.size = 3;
  f.h.client->send_frame("sim0", "r3", 0, Role::kLive, scene(0));
  f.h.bus->publish(proto::Channels().observation, bad);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (f.process->errors() == 0 && std::chrono::steady_clock::now() < deadline)
    f.process->poll(5);
  EXPECT_EQ(f.process->errors(), 1);
  EXPECT_EQ(f.actions.count({"r3", 0}), 0u);
  EXPECT_TRUE(f.step("r3", 1, 0));
  EXPECT_EQ(f.process->answered(), 1);
}

}  // namespace
}  // namespace uvd::policy
