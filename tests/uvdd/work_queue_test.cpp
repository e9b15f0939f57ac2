/// @file Per-stream queues: newest-wins for live frames, bounded demo frames, order, drain.

#include "daemon/uvdd/work_queue.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

namespace uvd::uvdd {
namespace {

Job frame(int index, std::int8_t role) {
  FrameJob job{};
  job.frame.frame_index = index;
  job.frame.role = role;
  return job;
}

int index_of(const Job& job) { return std::get<FrameJob>(job).frame.frame_index; }

// A frame whose image holds `bytes` bytes.
Job frame_of_bytes(int index, std::int8_t role, std::size_t bytes) {
  Job job = frame(index, role);
  std::get<FrameJob>(job).frame.image.data.assign(bytes, 0);
  return job;
}

TEST(WorkQueue, LiveFramesNewestWins) {
  WorkQueue queue(2, 10);
  Lane lane;
  EXPECT_EQ(queue.push(lane, frame(0, uvd::frame_t::ROLE_LIVE)), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(1, uvd::frame_t::ROLE_LIVE)), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(2, uvd::frame_t::ROLE_LIVE)), PushResult::kQueuedDroppedOldest);
  EXPECT_EQ(queue.depth(lane), 2);
  Lane* taken = nullptr;
  Job job;
  ASSERT_TRUE(queue.take(taken, job));
  EXPECT_EQ(index_of(job), 1);
  queue.finished(*taken);
  ASSERT_TRUE(queue.take(taken, job));
  EXPECT_EQ(index_of(job), 2);
  queue.finished(*taken);
}

TEST(WorkQueue, DemoFramesAreRefusedWhenFullNeverReplaced) {
  WorkQueue queue(1, 2);
  Lane lane;
  EXPECT_EQ(queue.push(lane, frame(0, uvd::frame_t::ROLE_DEMO)), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(1, uvd::frame_t::ROLE_DEMO)), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(2, uvd::frame_t::ROLE_DEMO)), PushResult::kRejectedFull);
  // Controls are never refused and live frames do not displace demo frames or controls: a
  // second live frame (the live queue holds one) drops the waiting live frame only.
  EXPECT_EQ(queue.push(lane, ControlJob{}), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(9, uvd::frame_t::ROLE_LIVE)), PushResult::kQueued);
  EXPECT_EQ(queue.push(lane, frame(10, uvd::frame_t::ROLE_LIVE)), PushResult::kQueuedDroppedOldest);
  EXPECT_EQ(queue.depth(lane), 4);
  std::vector<std::string> order;
  Lane* taken = nullptr;
  Job job;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(queue.take(taken, job));
    order.push_back(std::holds_alternative<ControlJob>(job) ? "control"
                                                            : std::to_string(index_of(job)));
    queue.finished(*taken);
  }
  EXPECT_EQ(order, (std::vector<std::string>{"0", "1", "control", "10"}));
  // The demo queue has room again.
  EXPECT_EQ(queue.push(lane, frame(2, uvd::frame_t::ROLE_DEMO)), PushResult::kQueued);
}

TEST(WorkQueue, OneStreamRunsInOrderOnOneWorkerAtATimeAndStopDrains) {
  WorkQueue queue(1000, 1000);
  Lane a, b;
  for (int i = 0; i < 500; ++i) {
    queue.push(a, frame(i, uvd::frame_t::ROLE_DEMO));
    queue.push(b, frame(i, uvd::frame_t::ROLE_DEMO));
  }
  std::vector<int> seen_a, seen_b;
  std::atomic<int> running_a{0};
  std::atomic<bool> overlap{false};
  auto worker = [&] {
    Lane* lane = nullptr;
    Job job;
    while (queue.take(lane, job)) {
      if (lane == &a) {
        if (running_a.fetch_add(1) != 0) overlap = true;
        seen_a.push_back(index_of(job));
        running_a.fetch_sub(1);
      } else {
        seen_b.push_back(index_of(job));
      }
      queue.finished(*lane);
    }
  };
  std::thread w1(worker), w2(worker), w3(worker);
  queue.stop();  // workers still drain everything queued
  w1.join();
  w2.join();
  w3.join();
  EXPECT_FALSE(overlap);
  ASSERT_EQ(seen_a.size(), 500u);
  ASSERT_EQ(seen_b.size(), 500u);
  for (int i = 0; i < 500; ++i) EXPECT_EQ(seen_a[i], i);
  EXPECT_EQ(queue.push(a, frame(0, uvd::frame_t::ROLE_LIVE)), PushResult::kRejectedStopping);
}

// Issue 23, finding 8: the count bounds alone let a stream queue 4096 frames of 4 MiB.
TEST(WorkQueue, EveryLaneIsBoundedInBytes) {
  WorkQueue queue(4, 1000, 1, {}, 10'000);
  Lane lane;
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(queue.push(lane, frame_of_bytes(i, uvd::frame_t::ROLE_DEMO, 3000)),
              PushResult::kQueued);
  // 9,000 bytes wait: a demo frame of 1,001 more is refused, one of 1,000 fits.
  EXPECT_EQ(queue.push(lane, frame_of_bytes(3, uvd::frame_t::ROLE_DEMO, 1001)),
            PushResult::kRejectedBytes);
  EXPECT_EQ(queue.push(lane, frame_of_bytes(3, uvd::frame_t::ROLE_DEMO, 1000)),
            PushResult::kQueued);
  // Full of demo frames: a live frame has nothing to replace.
  EXPECT_EQ(queue.push(lane, frame_of_bytes(4, uvd::frame_t::ROLE_LIVE, 1)),
            PushResult::kRejectedBytes);
  // A command is never refused; its subgoal images count.
  ControlJob control{};
  control.control.subgoal_images.resize(1);
  control.control.subgoal_images[0].data.assign(500, 0);
  EXPECT_EQ(job_bytes(control), 500);
  EXPECT_EQ(queue.push(lane, control), PushResult::kQueued);

  // Taking a job gives its bytes back.
  Lane* taken = nullptr;
  Job job;
  ASSERT_TRUE(queue.try_take(taken, job));
  queue.finished(*taken);
  EXPECT_EQ(queue.push(lane, frame_of_bytes(5, uvd::frame_t::ROLE_DEMO, 2500)),
            PushResult::kQueued);

  // Live frames: the oldest waiting ones make room for the newest.
  Lane live;
  EXPECT_EQ(queue.push(live, frame_of_bytes(0, uvd::frame_t::ROLE_LIVE, 6000)),
            PushResult::kQueued);
  EXPECT_EQ(queue.push(live, frame_of_bytes(1, uvd::frame_t::ROLE_LIVE, 6000)),
            PushResult::kQueuedDroppedOldest);
  EXPECT_EQ(queue.depth(live), 1);
}

// A stop drains for its grace only: then what waits is discarded and the workers end.
TEST(WorkQueue, StopDiscardsWhatIsStillQueuedAfterItsGrace) {
  std::int64_t now = 0;
  WorkQueue queue(10, 100, 1, [&] { return now; });
  Lane lane;
  for (int i = 0; i < 10; ++i) queue.push(lane, frame(i, uvd::frame_t::ROLE_DEMO));
  queue.push(lane, frame(10, uvd::frame_t::ROLE_LIVE));
  queue.stop(1'000'000'000);
  Lane* taken = nullptr;
  Job job;
  // Within the grace jobs run; each takes 0.4 s here.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(queue.take(taken, job));
    EXPECT_EQ(index_of(job), i);
    now += 400'000'000;
    queue.finished(*taken);
  }
  // 1.2 s after the stop: the 8 jobs left are discarded (7 demo frames, 1 live).
  EXPECT_FALSE(queue.take(taken, job));
  EXPECT_EQ(queue.discarded(), std::make_pair(std::int64_t{8}, std::int64_t{7}));
  EXPECT_EQ(queue.depth(lane), 0);
}

// Runs one job of `lane` taking `seconds` of (fake) worker time.
void run_one(WorkQueue& queue, std::int64_t& now, double seconds, Lane* expected) {
  Lane* taken = nullptr;
  Job job;
  ASSERT_TRUE(queue.try_take(taken, job));
  EXPECT_EQ(taken, expected);
  now += static_cast<std::int64_t>(seconds * 1e9);
  queue.finished(*taken);
}

TEST(WorkQueue, TheLaneThatUsedLeastWorkerTimeGoesFirst) {
  std::int64_t now = 0;
  WorkQueue queue(10, 10, 2, [&] { return now; });
  Lane heavy, light;
  queue.push(heavy, frame(0, uvd::frame_t::ROLE_LIVE));
  run_one(queue, now, 0.5, &heavy);
  // Both ready, heavy first in line: light has used nothing and goes first.
  queue.push(heavy, frame(1, uvd::frame_t::ROLE_LIVE));
  queue.push(light, frame(0, uvd::frame_t::ROLE_LIVE));
  run_one(queue, now, 0.005, &light);
  run_one(queue, now, 0.5, &heavy);
}

TEST(WorkQueue, TheLastIdleWorkerIsKeptForAStreamThatUsedLess) {
  std::int64_t now = 0;
  WorkQueue queue(10, 10, 2, [&] { return now; });
  Lane a, b, good;
  // a and b used a worker each for a while; good a little.
  for (Lane* lane : {&a, &b}) {
    queue.push(*lane, frame(0, uvd::frame_t::ROLE_LIVE));
    run_one(queue, now, 1.0, lane);
  }
  queue.push(good, frame(0, uvd::frame_t::ROLE_LIVE));
  run_one(queue, now, 0.005, &good);
  queue.push(a, frame(1, uvd::frame_t::ROLE_LIVE));
  queue.push(b, frame(1, uvd::frame_t::ROLE_LIVE));
  Lane* taken = nullptr;
  Job job;
  ASSERT_TRUE(queue.try_take(taken, job));  // one expensive stream may use one worker...
  Lane* first = taken;
  EXPECT_FALSE(queue.try_take(taken, job));  // ...but not the last one
  // good's frame arrives: it gets the kept worker at once.
  queue.push(good, frame(1, uvd::frame_t::ROLE_LIVE));
  ASSERT_TRUE(queue.try_take(taken, job));
  EXPECT_EQ(taken, &good);
  queue.finished(good);
  queue.finished(*first);
  // With good quiet for longer than the window, the workers are not held back.
  now += 3'000'000'000;
  queue.push(a, frame(2, uvd::frame_t::ROLE_LIVE));
  ASSERT_TRUE(queue.try_take(taken, job));
  ASSERT_TRUE(queue.try_take(taken, job));
}

}  // namespace
}  // namespace uvd::uvdd
