/// @file The client library against an in-process uvdd on memq://: answers, refusals surfaced
/// as ClientError with the daemon's error attached, timeouts.

#include <gtest/gtest.h>

#include <vector>

#include "clients/lib/uvd_client.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::client {
namespace {

using uvdd::testing::Harness;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, 40, 160, 120); }

uvd::subgoals_t record_demo(Harness& h, const std::string& id) {
  h.client->begin_demo("cam0", id);
  for (int t = 0; t < 120; ++t)
    h.client->send_frame("cam0", id, t, Role::kDemo, scene(t), Encoding::kPng);
  h.client->end_demo("cam0", id, 120);
  return h.client->wait_final_subgoals("cam0", id);
}

void record(Harness& h, const std::string& id) {
  const uvd::subgoals_t s = record_demo(h, id);
  ASSERT_TRUE(s.stored);
  ASSERT_EQ(s.num_frames, 120);
}

TEST(Client, RecordsFollowsAndGetsAGoalPerFrame) {
  Harness h("client_follow");
  record(h, "t1");
  h.client->follow_task("arm", "t1", GoalMode::kDistance, RewardMode::kUvd);
  for (int t = 0; t < 120; t += 10) {
    const std::int64_t utime = h.client->send_frame("arm", "r", t, Role::kLive, scene(t));
    const uvd::goal_t g = h.client->wait_goal("arm", "r", t);
    EXPECT_EQ(g.frame_utime, utime);
    EXPECT_EQ(g.task_id, "t1");
    EXPECT_EQ(g.goal_mode, uvd::control_t::GOAL_MODE_DISTANCE);
    EXPECT_EQ(g.reward_mode, uvd::control_t::REWARD_MODE_UVD);
  }
  h.client->request_tasks();
  const uvd::task_list_t tasks = h.client->wait_tasks();
  ASSERT_EQ(tasks.num_tasks, 1);
  EXPECT_EQ(tasks.tasks[0].id, "t1");
}

TEST(Client, InlineSubgoalImagesAreFollowed) {
  Harness h("client_inline");
  // Subgoals: the end of the first stage (the block has slid, frames 36..40) and the end of the
  // scene (the ball is up, frames 116..119).
  h.client->follow_images("arm", {scene(40), scene(119)});
  std::vector<uvd::goal_t> goals;
  std::vector<int> switches;
  for (int t = 0; t < 120; ++t) {
    h.client->send_frame("arm", "r", t, Role::kLive, scene(t));
    goals.push_back(h.client->wait_goal("arm", "r", t));
    if (goals.back().switched) switches.push_back(t);
  }
  EXPECT_EQ(goals.front().num_goals, 2);
  EXPECT_EQ(goals.front().goal_frame, -1);
  EXPECT_TRUE(goals.front().task_id.empty());
  // The goal advances twice: to the second image as the first stage ends, and past it (done)
  // only as the scene ends, not before.
  ASSERT_EQ(switches.size(), 2u);
  EXPECT_GT(switches[0], 20);
  EXPECT_LE(switches[0], 40);
  EXPECT_GE(switches[1], 100);
  for (int t = 0; t < 120; ++t) {
    EXPECT_EQ(goals[t].goal_index, t <= switches[0] ? 0 : 1) << t;
    EXPECT_EQ(goals[t].done, t >= switches[1]) << t;
  }
  EXPECT_EQ(goals[switches[0]].next_goal_index, 1);
  EXPECT_EQ(goals[switches[1]].next_goal_index, 2);
}

TEST(Client, RefusalsCarryTheDaemonsError) {
  Harness h("client_refusal");
  record(h, "t1");
  // A rejected frame: wait_goal throws with the error attached.
  uvd::frame_t bad{};
  bad.stream = "arm";
  bad.episode = "r";
  bad.frame_index = 3;
  bad.role = uvd::frame_t::ROLE_LIVE;
  bad.image.encoding = uvd::image_data_t::ENCODING_JPEG;
  bad.image.data = {0xFF, 0xD8, 0xFF, 0x00};
  bad.image.size = 4;
  h.client->send_frame(bad);
  try {
    h.client->wait_goal("arm", "r", 3);
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "decode_failed");
    EXPECT_EQ(e.error->frame_index, 3);
  }
  // A demo whose id exists.
  h.client->begin_demo("cam1", "t1");
  h.client->end_demo("cam1", "t1", 0);
  try {
    h.client->wait_final_subgoals("cam1", "t1");
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "task_exists");
  }
}

// Issue 22: a stream told to follow an unknown task kept getting the old task's goals, and
// follow_task() raised nothing.
TEST(Client, FollowTaskIsConfirmedOrThrowsAndARefusedOneLeavesNoTask) {
  Harness h("client_follow_refused");
  record(h, "pick-1");
  const uvd::following_t ack = h.client->follow_task("cam0", "pick-1");
  EXPECT_EQ(ack.stream, "cam0");
  EXPECT_EQ(ack.task_id, "pick-1");
  EXPECT_GE(ack.num_goals, 1);
  h.client->send_frame("cam0", "r", 0, Role::kLive, scene(0));
  EXPECT_EQ(h.client->wait_goal("cam0", "r", 0).task_id, "pick-1");

  try {
    h.client->follow_task("cam0", "nope");
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "unknown_task");
    EXPECT_NE(std::string(e.what()).find("no task 'nope'"), std::string::npos) << e.what();
  }
  // uvdd dropped the old task: the next live frame is refused, not answered for pick-1.
  h.client->send_frame("cam0", "r", 1, Role::kLive, scene(1));
  try {
    const uvd::goal_t g = h.client->wait_goal("cam0", "r", 1);
    FAIL() << "a goal of task '" << g.task_id << "'";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error) << e.what();
    EXPECT_EQ(e.error->code, "no_task");
  }
  // Following a known task again works.
  EXPECT_EQ(h.client->follow_task("cam0", "pick-1").task_id, "pick-1");
  h.client->send_frame("cam0", "r", 2, Role::kLive, scene(2));
  EXPECT_EQ(h.client->wait_goal("cam0", "r", 2).task_id, "pick-1");
}

TEST(Client, AGoalOfAnotherTaskThanTheFollowedOneIsNeverReturned) {
  Harness h("client_foreign_goal");
  record(h, "pick-1");
  record(h, "pick-2");
  h.client->follow_task("cam0", "pick-1");
  int delivered = 0;
  h.client->on_goal([&](const uvd::goal_t& g) {
    EXPECT_EQ(g.task_id, "pick-1");
    ++delivered;
  });
  // Another process switches the stream to another task.
  Client other(*h.bus, h.config.prefix);
  EXPECT_EQ(other.follow_task("cam0", "pick-2").task_id, "pick-2");
  h.client->send_frame("cam0", "r", 0, Role::kLive, scene(0));
  try {
    const uvd::goal_t g = h.client->wait_goal("cam0", "r", 0);
    FAIL() << "a goal of task '" << g.task_id << "'";
  } catch (const ClientError& e) {
    EXPECT_FALSE(e.error);
    EXPECT_NE(std::string(e.what()).find("answered for task 'pick-2'"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(delivered, 0);
  // The client that follows pick-2 gets its goal.
  EXPECT_EQ(other.wait_goal("cam0", "r", 0).task_id, "pick-2");
}

TEST(Client, FollowTaskWithNoDaemonTimesOut) {
  auto bus = bus::make_lcm_bus("memq://");
  Client client(*bus);
  try {
    client.follow_task("cam0", "t1", GoalMode::kDefault, RewardMode::kDefault,
                       std::chrono::milliseconds(300), std::chrono::milliseconds(100));
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    EXPECT_FALSE(e.error);
    EXPECT_NE(std::string(e.what()).find("confirm SET_TASK"), std::string::npos) << e.what();
  }
}

TEST(Client, APolicyStartedAfterTheDemoFetchesTheTasksSubgoals) {
  Harness h("client_fetch");
  const uvd::subgoals_t demo = record_demo(h, "t1");
  ASSERT_TRUE(demo.stored);
  ASSERT_GE(demo.num_subgoals, 2);

  Client policy(*h.bus, h.config.prefix);  // created after END_DEMO: it saw no subgoal list
  const uvd::subgoals_t got = policy.fetch_task_subgoals("t1");
  EXPECT_EQ(got.episode, "t1");
  EXPECT_TRUE(got.is_final);
  EXPECT_TRUE(got.stored);
  EXPECT_EQ(got.encoder, demo.encoder);
  EXPECT_EQ(got.dim, demo.dim);
  EXPECT_EQ(got.subgoals, demo.subgoals);
  EXPECT_EQ(got.subgoal_frames, demo.subgoal_frames);
  EXPECT_EQ(got.budgets, demo.budgets);
  EXPECT_EQ(got.embeddings, demo.embeddings);
  // Every client hears every answer: the harness's client kept the one above, yet asking gets
  // it a fresh answer, not that kept one (the task might have been recorded again meanwhile).
  EXPECT_GT(h.client->fetch_task_subgoals("t1").utime, got.utime);
}

// A sender that missed uvdd's answer to END_DEMO (here: a client not yet listening) gets it
// with finish_demo: a repeated END_DEMO of a stored demo is answered with the stored list.
TEST(Client, FinishDemoGetsTheListOfADemoAlreadyEnded) {
  Harness h("client_finish_again");
  const uvd::subgoals_t first = record_demo(h, "t1");
  ASSERT_TRUE(first.stored);
  Client late(*h.bus, h.config.prefix);
  const uvd::subgoals_t again = late.finish_demo("cam0", "t1", 120);
  EXPECT_TRUE(again.is_final);
  EXPECT_TRUE(again.stored);
  EXPECT_EQ(again.stream, "cam0");
  EXPECT_EQ(again.subgoal_frames, first.subgoal_frames);
  EXPECT_EQ(again.missing_frames, first.missing_frames);
  // A demo never begun is refused at once, not waited for until the timeout.
  try {
    late.finish_demo("cam0", "t2", 10, std::chrono::seconds(20));
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "no_demo");
  }
}

TEST(Client, FetchingATaskTheDaemonDoesNotHaveThrowsItsError) {
  Harness h("client_fetch_unknown");
  record(h, "t1");
  Client policy(*h.bus, h.config.prefix);
  try {
    policy.fetch_task_subgoals("t9");
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "unknown_task");
    EXPECT_EQ(e.error->episode, "t9");
    EXPECT_NE(std::string(e.what()).find("task_id: no task 't9'"), std::string::npos) << e.what();
  }
  try {
    policy.fetch_task_subgoals("");
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    ASSERT_TRUE(e.error);
    EXPECT_EQ(e.error->code, "bad_task_id");
    EXPECT_EQ(e.error->text, "task_id: is empty");
  }
  // A refusal of another id, arriving while it waits, does not answer a fetch.
  policy.request_task_subgoals("t8");
  EXPECT_EQ(policy.fetch_task_subgoals("t1").episode, "t1");
  // Nor does one kept from before the task existed: the harness's client heard t9 refused.
  record(h, "t9");
  EXPECT_EQ(h.client->fetch_task_subgoals("t9").episode, "t9");
}

TEST(Client, WaitingForNothingTimesOut) {
  auto bus = bus::make_lcm_bus("memq://");
  Client client(*bus);
  EXPECT_THROW(client.wait_goal("arm", "r", 0, std::chrono::milliseconds(50)), ClientError);
  EXPECT_THROW(client.wait_status(std::chrono::milliseconds(50)), ClientError);
  try {
    client.fetch_task_subgoals("t1", std::chrono::milliseconds(50));
    FAIL() << "no ClientError";
  } catch (const ClientError& e) {
    EXPECT_FALSE(e.error);
  }
}

TEST(Client, DestroyedBeforeTheSharedBusHandlesItsGoalHearsNothing) {
  auto bus = bus::make_lcm_bus("memq://");
  Client survivor(*bus);
  int dropped_calls = 0;
  uvd::goal_t goal{};
  goal.stream = "arm";
  goal.episode = "r";
  goal.frame_index = 3;
  {
    Client dropped(*bus);
    dropped.on_goal([&](const uvd::goal_t&) { ++dropped_calls; });
    bus->publish(dropped.channels().goal, goal);
  }
  // The survivor's answer proves the bus handled the goal the dropped client was waiting for.
  EXPECT_EQ(survivor.wait_goal("arm", "r", 3).frame_index, 3);
  EXPECT_EQ(dropped_calls, 0);
}

}  // namespace
}  // namespace uvd::client
