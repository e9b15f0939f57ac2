/// @file uvdd in-process over memq://: finalising a long demo (decomposing, storing with two
/// fsyncs, publishing) stalls neither the bus thread nor the other streams: a live stream keeps
/// getting its goals and the heartbeat keeps coming while END_DEMO of 20,000 frames runs.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;
using Clock = std::chrono::steady_clock;

constexpr int kLongDemoFrames = 20000;
constexpr int kBatch = 1000;  // demo frames sent before waiting for their embeddings
constexpr int kStage = 20;    // frames per stage of the short task's scene
constexpr std::chrono::milliseconds kLivePeriod{20};  // between live frames and heartbeats

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// The largest gap between consecutive times of `times` inside [from, to], the window's edges
// counting as times (so a window without any time has a gap of its whole length).
double max_gap(const std::vector<Clock::time_point>& times, Clock::time_point from,
               Clock::time_point to) {
  double gap = 0;
  Clock::time_point previous = from;
  for (const Clock::time_point t : times) {
    if (t < from || t > to) continue;
    gap = std::max(gap, seconds_between(previous, t));
    previous = t;
  }
  return std::max(gap, seconds_between(previous, to));
}

TEST(DaemonIntake, LiveStreamIsServedWhileALongDemoIsFinalised) {
  Harness h("intake", [](Config& c) {
    c.workers = 2;               // one for the long demo, one for the live stream
    c.demo_queue = 2 * kBatch;   // no demo frame is ever dropped
    c.provisional_interval = 0;  // only the finalisation is measured
    c.max_demo_frames = kLongDemoFrames;
    c.max_stream_rate = 1e6;  // the demo is sent as fast as memq takes it
  });

  // A short task for the live stream to follow.
  const auto scene = [](int t) { return encode::testing::scene_frame(t, kStage, 160, 120); };
  h.client->begin_demo("cam1", "short");
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_frame("cam1", "short", t, client::Role::kDemo, scene(t),
                         client::Encoding::kRgb8);
  h.client->end_demo("cam1", "short", 3 * kStage);
  ASSERT_TRUE(h.client->wait_final_subgoals("cam1", "short").stored);
  h.client->follow_task("live", "short");

  // The long demo: tiny raw images, so recording is quick; the pixel encoder still makes
  // 3072-dimensional embeddings, so the task is 20,000 x 3072 floats to decompose and store.
  int embedded = 0;
  h.client->on_embedding([&](const uvd::embedding_t& e) { embedded += e.stream == "cam0"; });
  h.client->begin_demo("cam0", "long");
  const cv::Mat tiny = scene(0)(cv::Rect(0, 0, 8, 8)).clone();
  for (int sent = 0; sent < kLongDemoFrames; sent += kBatch) {
    for (int t = sent; t < sent + kBatch; ++t)
      h.client->send_frame("cam0", "long", t, client::Role::kDemo, tiny, client::Encoding::kRgb8);
    ASSERT_TRUE(h.pump_until([&] { return embedded == sent + kBatch; }, 60)) << embedded;
  }

  std::vector<Clock::time_point> heartbeats;
  h.client->on_status([&](const uvd::status_t&) { heartbeats.push_back(Clock::now()); });
  std::vector<Clock::time_point> goals;
  h.client->on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "live") goals.push_back(Clock::now());
  });
  bool finalised = false;
  bool stored = false;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) {
    if (s.episode == "long" && s.is_final) {
      finalised = true;
      stored = s.stored;
    }
  });

  // While END_DEMO runs, the live stream sends a frame every kLivePeriod (a 50 Hz camera), or
  // when its previous goal came back if that took longer, and the bus thread publishes the
  // heartbeat as often (the 1 Hz heartbeat's work, so that some of it certainly falls inside
  // the finalisation however fast this machine is).
  const cv::Mat live_image = scene(kStage);
  const Clock::time_point start = Clock::now();
  h.client->end_demo("cam0", "long", kLongDemoFrames);
  int live_frames = 0;
  while (!finalised) {
    const Clock::time_point next = Clock::now() + kLivePeriod;
    h.daemon->publish_status();
    const std::size_t before = goals.size();
    h.client->send_frame("live", "rollout", live_frames++, client::Role::kLive, live_image,
                         client::Encoding::kRgb8);
    ASSERT_TRUE(h.pump_until([&] { return goals.size() > before || finalised; }, 120));
    h.pump_until([&] { return Clock::now() >= next || finalised; });
  }
  const Clock::time_point end = Clock::now();
  ASSERT_TRUE(stored);

  const double finalisation_s = seconds_between(start, end);
  const double goal_gap_s = max_gap(goals, start, end);
  const double heartbeat_gap_s = max_gap(heartbeats, start, end);
  std::printf(
      "finalisation %.3f s: %d live frames, max gap between live goals %.3f s, between "
      "heartbeats %.3f s\n",
      finalisation_s, live_frames, goal_gap_s, heartbeat_gap_s);
  // Served means within a second, and in a small part of the finalisation (with the state lock
  // held across it, the bus thread waited in the heartbeat for all of it).
  const double bound_s = std::min(1.0, finalisation_s / 2);
  EXPECT_LT(goal_gap_s, bound_s);
  EXPECT_LT(heartbeat_gap_s, bound_s);
  EXPECT_TRUE(h.errors.empty()) << h.errors.front().code << ": " << h.errors.front().text;
}

}  // namespace
}  // namespace uvd::uvdd
