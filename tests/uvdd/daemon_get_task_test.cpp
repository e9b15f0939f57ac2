/// @file GET_TASK in-process over memq://: a process that starts after the demo gets the stored
/// task's final subgoal list over the bus, exactly as END_DEMO published it, also after uvdd
/// restarts on the same data directory; bad ids get an error naming task_id.

#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "daemon/core/decompose.h"
#include "proto_lcm/image_codec.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;

constexpr int kFrames = 120;
constexpr int kSentFrames = 124;  // END_DEMO's count: frames 120..123 never arrive

cv::Mat scene(int t) { return encode::testing::scene_frame(t, 40, 160, 120); }

// A demo with frames 50..52 skipped and 120..123 announced but never sent.
uvd::subgoals_t record_demo_with_gaps(Harness& h, const std::string& id) {
  h.client->begin_demo("cam0", id);
  for (int t = 0; t < kFrames; ++t)
    if (t < 50 || t > 52)
      h.client->send_frame("cam0", id, t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo("cam0", id, kSentFrames);
  return h.client->wait_final_subgoals("cam0", id);
}

void send_get_task(Harness& h, const std::string& task_id, const std::string& stream) {
  uvd::control_t c{};
  c.utime = bus::now_utime();
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_GET_TASK;
  c.num_frames = -1;
  c.task_id = task_id;
  h.bus->publish(proto::Channels(h.config.prefix).control, c);
}

// What a process that starts now gets: a new client on the bus that saw nothing of the demo
// sends GET_TASK and takes the first final list of the task.
uvd::subgoals_t get_task_as_a_new_process(Harness& h, const std::string& task_id,
                                          const std::string& stream) {
  client::Client late(*h.bus, h.config.prefix);
  std::optional<uvd::subgoals_t> answer;
  late.on_subgoals([&](const uvd::subgoals_t& s) {
    if (s.is_final && s.episode == task_id && !answer) answer = s;
  });
  send_get_task(h, task_id, stream);
  if (!h.pump_until([&] { return answer.has_value(); }))
    throw std::runtime_error("no answer to GET_TASK " + task_id);
  return *answer;
}

// Everything the stored task determines is what the demo's final list had.
void expect_same_task_content(const uvd::subgoals_t& got, const uvd::subgoals_t& demo) {
  EXPECT_EQ(got.episode, demo.episode);
  EXPECT_EQ(got.encoder, demo.encoder);
  EXPECT_EQ(got.num_frames, demo.num_frames);
  EXPECT_EQ(got.dim, demo.dim);
  EXPECT_EQ(got.min_interval, demo.min_interval);
  EXPECT_EQ(got.gamma, demo.gamma);
  EXPECT_EQ(got.window, demo.window);
  EXPECT_EQ(got.normalize, demo.normalize);
  EXPECT_EQ(got.num_subgoals, demo.num_subgoals);
  EXPECT_EQ(got.subgoals, demo.subgoals);
  EXPECT_EQ(got.subgoal_frames, demo.subgoal_frames);
  EXPECT_EQ(got.budgets, demo.budgets);
  EXPECT_EQ(got.embeddings, demo.embeddings);  // the same floats, bit for bit
  ASSERT_EQ(got.thumbnails.size(), demo.thumbnails.size());
  for (std::size_t k = 0; k < got.thumbnails.size(); ++k)
    EXPECT_EQ(got.thumbnails[k].data, demo.thumbnails[k].data) << k;
  EXPECT_EQ(got.num_missing, demo.num_missing);
  EXPECT_EQ(got.missing_frames, demo.missing_frames);
}

TEST(DaemonGetTask, AProcessStartedAfterTheDemoGetsTheEndDemoList) {
  Harness h("get_task");
  const uvd::subgoals_t demo = record_demo_with_gaps(h, "demo-1");
  ASSERT_TRUE(demo.stored);
  ASSERT_GE(demo.num_subgoals, 2);
  ASSERT_EQ(demo.num_missing, 3 + (kSentFrames - kFrames));
  // Rows and frame indices differ after the gap, so a mix-up of the two shows.
  ASSERT_NE(demo.subgoals, demo.subgoal_frames);

  const uvd::subgoals_t got = get_task_as_a_new_process(h, "demo-1", "policy-0");
  expect_same_task_content(got, demo);
  EXPECT_EQ(got.stream, "policy-0");  // echoed
  EXPECT_TRUE(got.is_final);
  EXPECT_TRUE(got.stored);
  EXPECT_EQ(got.num_dropped, -1);
  EXPECT_EQ(got.decompose_ms, 0);

  // And what it says holds on its own (the END_DEMO list is built by the same code): the
  // frame of each row skips the gap, the budgets are the rows', the embeddings those of the
  // frames the client sent.
  for (int k = 0; k < got.num_subgoals; ++k) {
    const int row = got.subgoals[k];
    EXPECT_EQ(got.subgoal_frames[k], row < 50 ? row : row + 3) << k;
    const Embedding sent = h.encoder->encode_one(proto::decode(
        proto::encode(scene(got.subgoal_frames[k]), uvd::image_data_t::ENCODING_PNG)));
    ASSERT_EQ(got.embeddings[k].size(), static_cast<std::size_t>(sent.size()));
    for (int j = 0; j < sent.size(); ++j) ASSERT_FLOAT_EQ(got.embeddings[k][j], sent(j)) << k;
  }
  EXPECT_EQ(got.budgets, budgets(got.subgoals));
  EXPECT_EQ(got.missing_frames, (std::vector<int>{50, 51, 52, 120, 121, 122, 123}));
}

TEST(DaemonGetTask, BadIdsAreRefusedNamingTaskIdAndTheDaemonKeepsServing) {
  Harness h("get_task_bad");
  const uvd::subgoals_t demo = record_demo_with_gaps(h, "demo-1");
  ASSERT_TRUE(demo.stored);
  std::vector<uvd::subgoals_t> answers;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) { answers.push_back(s); });
  h.errors.clear();

  send_get_task(h, "no-such-task", "");
  const uvd::error_t* unknown = h.wait_error("unknown_task");
  ASSERT_NE(unknown, nullptr);
  EXPECT_EQ(unknown->episode, "no-such-task");
  EXPECT_EQ(unknown->channel, h.client->channels().control);
  EXPECT_NE(unknown->text.find("task_id"), std::string::npos) << unknown->text;
  EXPECT_NE(unknown->text.find("'no-such-task'"), std::string::npos) << unknown->text;

  send_get_task(h, "", "");
  const uvd::error_t* empty = h.wait_error("bad_task_id");
  ASSERT_NE(empty, nullptr);
  EXPECT_EQ(empty->text, "task_id: is empty");

  send_get_task(h, "demo-1", "two words");
  const uvd::error_t* stream = h.wait_error("bad_stream");
  ASSERT_NE(stream, nullptr);
  EXPECT_NE(stream->text.find("stream:"), std::string::npos) << stream->text;
  EXPECT_TRUE(answers.empty());

  send_get_task(h, "demo-1", "");
  ASSERT_TRUE(h.pump_until([&] { return !answers.empty(); }));
  expect_same_task_content(answers.front(), demo);
  EXPECT_EQ(h.errors.size(), 3u);
}

TEST(DaemonGetTask, WhatTheDaemonAcknowledgedIsServedAfterARestart) {
  Harness h("get_task_restart");
  const uvd::subgoals_t demo = record_demo_with_gaps(h, "demo-1");
  ASSERT_TRUE(demo.stored);

  // A new uvdd process on the same data directory: new bus, store and daemon.
  h.client.reset();
  h.daemon.reset();
  h.store.reset();
  h.bus = bus::make_lcm_bus("memq://");
  h.store = std::make_unique<TaskStore>(h.dir);
  h.daemon = std::make_unique<Daemon>(h.config, *h.bus, *h.encoder, *h.store);

  const uvd::subgoals_t got = get_task_as_a_new_process(h, "demo-1", "");
  expect_same_task_content(got, demo);
  EXPECT_TRUE(got.stream.empty());
  EXPECT_TRUE(got.is_final);
  EXPECT_TRUE(got.stored);
}

// Issue 23, finding 4: a page held at least one subgoal, so a task of 65,536-d embeddings went
// out in pages of 262 KB although max-output-bytes was 60,000. Such an answer is refused.
TEST(DaemonGetTask, AnAnswerThatCannotBeSplitIntoPagesOfMaxOutputBytesIsRefused) {
  Harness h("get_task_wide");
  const uvd::subgoals_t demo = record_demo_with_gaps(h, "demo-1");
  ASSERT_TRUE(demo.stored);
  // The stored task again under another id, its embeddings 20,000-d (80 KB a subgoal); a
  // loaded task's record keeps no embedding rows (they are in its matrix).
  uvd::task_t wide = h.store->get("demo-1")->record;
  wide.id = "wide";
  wide.encoder = "wide-test-encoder";
  wide.dim = 20000;
  wide.embeddings.assign(static_cast<std::size_t>(wide.num_frames),
                         std::vector<float>(20000, 0.5F));
  h.store->put(wide);
  std::vector<uvd::subgoals_t> answers;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) { answers.push_back(s); });
  h.errors.clear();
  send_get_task(h, "wide", "");
  const uvd::error_t* refused = h.wait_error("too_large");
  ASSERT_NE(refused, nullptr);
  EXPECT_EQ(refused->episode, "wide");
  EXPECT_NE(refused->text.find("over max-output-bytes = 60000"), std::string::npos)
      << refused->text;
  h.pump_until([] { return false; }, 0.3);
  EXPECT_TRUE(answers.empty());
  // The client library gives up at once (no re-asking until its timeout), naming why.
  client::Client late(*h.bus, h.config.prefix);
  const auto start = std::chrono::steady_clock::now();
  try {
    late.fetch_task_subgoals("wide", std::chrono::seconds(20));
    ADD_FAILURE() << "fetched";
  } catch (const client::ClientError& e) {
    EXPECT_NE(std::string(e.what()).find("too_large"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

// Issue 23, finding 4: every GET_TASK was answered, so 45-byte requests bought megabytes of
// answers. Requests are rate-limited per requester (the stream field) and in total.
TEST(DaemonGetTask, LibraryRequestsAreRateLimitedPerRequesterAndInTotal) {
  Harness h("get_task_rate", [](Config& c) {
    c.library_request_rate = 2;  // 4 back to back (2 s burst)
    c.library_total_rate = 5;    // 10 back to back
  });
  const uvd::subgoals_t demo = record_demo_with_gaps(h, "demo-1");
  ASSERT_TRUE(demo.stored);
  std::map<std::string, int> answers;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) {
    if (s.episode == "demo-1") ++answers[s.stream];
  });
  h.errors.clear();
  // 9 requests of requester a, one at a time (a pending one would answer a repeat): 4
  // answered, 5 refused (each with its error: error-burst is 5).
  for (int i = 0; i < 9; ++i) {
    send_get_task(h, "demo-1", "a");
    h.pump_until([&] { return answers["a"] + static_cast<int>(h.errors.size()) > i; }, 5);
  }
  EXPECT_EQ(answers["a"], 4);
  const uvd::error_t* limited = h.wait_error("rate_limited");
  ASSERT_NE(limited, nullptr);
  EXPECT_EQ(limited->stream, "a");
  EXPECT_NE(limited->text.find("GET_TASK: more than library-request-rate = 2"), std::string::npos)
      << limited->text;
  // Others are still answered, until the total is spent: 10 in all.
  for (const std::string requester : {"b", "c", "d", "e", "f", "g", "h", "i"}) {
    const std::size_t errors = h.errors.size();
    send_get_task(h, "demo-1", requester);
    h.pump_until([&] { return answers[requester] > 0 || h.errors.size() > errors; }, 5);
  }
  int answered = 0;
  for (const auto& [requester, n] : answers) answered += n;
  EXPECT_EQ(answered, 10);
  bool total = false;
  for (const auto& e : h.errors)
    total |= e.text.find("more than library-total-rate = 5") != std::string::npos;
  EXPECT_TRUE(total);
}

}  // namespace
}  // namespace uvd::uvdd
