/// @file uvdd in-process over memq://: one memory budget (--max-memory) over the queues, the
/// demos being recorded and the loaded tasks. Past its shares new demos and then demo frames are
/// refused with over_memory, live frames are served, and what a demo held is given back when it
/// ends (issue 23, finding 7).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;

constexpr int kStage = 40;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, kStage, 160, 120); }

// The first error of `code` on `stream` whose text has `mention`, or null (no pumping).
const uvd::error_t* find_error(const Harness& h, const std::string& code, const std::string& stream,
                               const std::string& mention) {
  for (const auto& e : h.errors)
    if (e.code == code && e.stream == stream && e.text.find(mention) != std::string::npos)
      return &e;
  return nullptr;
}

TEST(DaemonMemory, PastTheBudgetNewDemosAndDemoFramesAreRefusedLiveFramesServed) {
  // 64 MiB: new demos are admitted below 32 MiB counted, demo frames below 48 MiB. A frame of
  // 65,536 floats holds 256 KiB and counts 1 MiB (the demo and the three copies its end makes).
  constexpr int kDim = 65536;
  Harness h("memory_budget", [](Config& c) {
    c.max_memory = std::int64_t{64} << 20;
    c.provisional_interval = 0;
    c.max_stream_rate = 1e6;
    c.error_burst = 1'000'000;     // every refusal published
    c.max_missing_fraction = 1.0;  // the demo is stored with the frames it has
  });
  // A small task of the pixel encoder, followed by a live stream.
  h.client->begin_demo("cam0", "t");
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_frame("cam0", "t", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  ASSERT_TRUE(h.client->finish_demo("cam0", "t", 3 * kStage).stored);
  h.client->follow_task("live", "t");
  int live_frames = 0;
  const auto live_goal_is_served = [&] {
    const int i = live_frames++;
    h.client->send_frame("live", "r", i, client::Role::kLive, scene(i % (3 * kStage)),
                         client::Encoding::kPng);
    return h.client->wait_goal("live", "r", i).frame_index == i;
  };

  // One frame of the big demo at a time (each recorded or refused before the next is sent),
  // until the first refusal.
  int embedded = 0;
  h.client->on_embedding([&](const uvd::embedding_t& e) { embedded += e.episode == "big"; });
  const std::vector<float> values(kDim, 0.5F);
  h.client->begin_demo("big", "big");
  int sent = 0;
  const uvd::error_t* frame_refused = nullptr;
  while (frame_refused == nullptr && sent < 100) {
    h.client->send_embedding("big", "big", sent, client::Role::kDemo, "wide-test-encoder", values);
    ++sent;
    ASSERT_TRUE(h.pump_until([&] {
      frame_refused = find_error(h, "over_memory", "big", "frame dropped");
      return embedded == sent || frame_refused != nullptr;
    })) << "frame "
        << sent - 1 << " was neither recorded nor refused";
    if (sent % 8 == 0) {
      EXPECT_TRUE(live_goal_is_served()) << "while the big demo grows";
    }
  }
  ASSERT_NE(frame_refused, nullptr) << "100 frames (100 MiB counted) recorded within 64 MiB";
  // 48 frames count 48 MiB (one more may pass while the count of the one before is updated).
  EXPECT_GE(embedded, 44);
  EXPECT_LE(embedded, 49);
  EXPECT_EQ(frame_refused->frame_index, embedded);
  EXPECT_NE(frame_refused->text.find("max-memory = 64 MiB"), std::string::npos)
      << frame_refused->text;

  // A new demo is refused (past half), its frames get that refusal; live frames are served.
  h.client->begin_demo("late", "late");
  h.client->send_embedding("late", "late", 0, client::Role::kDemo, "wide-test-encoder", values);
  ASSERT_TRUE(h.pump_until([&] {
    return find_error(h, "over_memory", "late", "demo refused") != nullptr;
  })) << "BEGIN_DEMO admitted at 48 MiB of 64";
  EXPECT_TRUE(live_goal_is_served()) << "past the budget's shares";

  // Ended, the big demo is stored and counted among the loaded tasks (12 MiB, once): new demos
  // are admitted again.
  const uvd::subgoals_t big = h.client->finish_demo("big", "big", sent);
  EXPECT_TRUE(big.stored);
  EXPECT_EQ(big.num_frames, embedded);
  h.errors.clear();
  h.client->begin_demo("late", "again");
  h.client->send_embedding("late", "again", 0, client::Role::kDemo, "wide-test-encoder", values);
  const uvd::subgoals_t again = h.client->finish_demo("late", "again", 1);
  EXPECT_TRUE(again.stored);
  EXPECT_EQ(again.num_frames, 1);
  for (const auto& e : h.errors) EXPECT_NE(e.code, "over_memory") << e.stream << ": " << e.text;
  EXPECT_TRUE(live_goal_is_served());
}

}  // namespace
}  // namespace uvd::uvdd
