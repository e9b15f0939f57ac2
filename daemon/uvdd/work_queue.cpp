/// @file WorkQueue.

#include "daemon/uvdd/work_queue.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "daemon/bus/bus.h"

namespace uvd::uvdd {
namespace {

constexpr double kUsageTimeConstantS = 0.25;
constexpr std::int64_t kActiveWindowNs = 2'000'000'000;
// How often a worker held back by the fair-share rule looks again (usage decays meanwhile).
constexpr auto kRecheck = std::chrono::milliseconds(5);

bool is_demo(const Job& job) {
  const auto* frame = std::get_if<FrameJob>(&job);
  return frame != nullptr && frame->frame.role == uvd::frame_t::ROLE_DEMO;
}

bool is_live(const Job& job) { return std::holds_alternative<FrameJob>(job) && !is_demo(job); }

}  // namespace

WorkQueue::WorkQueue(int live_capacity, int demo_capacity, int workers, Clock clock)
    : live_capacity_(live_capacity),
      demo_capacity_(demo_capacity),
      workers_(workers),
      clock_(clock ? std::move(clock) : Clock(bus::steady_ns)) {}

void WorkQueue::decay(Lane& lane, std::int64_t now) const {
  const double dt_s = static_cast<double>(now - lane.usage_ns) * 1e-9;
  if (dt_s > 0) lane.usage_s *= std::exp(-dt_s / kUsageTimeConstantS);
  lane.usage_ns = now;
}

Lane* WorkQueue::choose(std::int64_t now) {
  if (ready_.empty()) return nullptr;
  for (auto it = active_.begin(); it != active_.end();)
    it = now - it->second > kActiveWindowNs ? active_.erase(it) : std::next(it);
  auto least = ready_.end();
  for (auto it = ready_.begin(); it != ready_.end(); ++it) {
    decay(**it, now);
    if (least == ready_.end() || (*it)->usage_s < (*least)->usage_s) least = it;
  }
  Lane* lane = *least;
  // The last idle worker is kept for an active stream that used no more and is not scheduled
  // (neither ready, where it would be the least used, nor running): jobs are not preempted,
  // so only an idle worker lets it start its next frame at once.
  if (!stopping_ && workers_ >= 2 && running_ + 1 >= workers_) {
    for (const auto& [other, seen] : active_) {
      decay(*other, now);
      if (!other->scheduled && other->usage_s <= lane->usage_s) return nullptr;
    }
  }
  ready_.erase(least);
  return lane;
}

PushResult WorkQueue::push(Lane& lane, Job job) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stopping_) return PushResult::kRejectedStopping;
  active_[&lane] = clock_();
  PushResult result = PushResult::kQueued;
  if (is_demo(job)) {
    if (lane.demo_frames >= demo_capacity_) return PushResult::kRejectedFull;
    ++lane.demo_frames;
  } else if (is_live(job)) {
    if (lane.live_frames >= live_capacity_) {
      // Newest wins: drop the oldest waiting live frame.
      for (auto it = lane.jobs.begin(); it != lane.jobs.end(); ++it) {
        if (is_live(*it)) {
          lane.jobs.erase(it);
          --lane.live_frames;
          result = PushResult::kQueuedDroppedOldest;
          break;
        }
      }
    }
    ++lane.live_frames;
  }
  lane.jobs.push_back(std::move(job));
  if (!lane.scheduled) {
    lane.scheduled = true;
    ready_.push_back(&lane);
    lock.unlock();
    ready_cv_.notify_one();
  }
  return result;
}

bool WorkQueue::take_locked(Lane*& lane, Job& job) {
  const std::int64_t now = clock_();
  Lane* chosen = choose(now);
  if (chosen == nullptr) return false;
  ++running_;
  lane = chosen;
  lane->started_ns = now;
  job = std::move(lane->jobs.front());
  lane->jobs.pop_front();
  if (is_demo(job)) {
    --lane->demo_frames;
  } else if (is_live(job)) {
    --lane->live_frames;
  }
  return true;
}

bool WorkQueue::try_take(Lane*& lane, Job& job) {
  std::lock_guard<std::mutex> lock(mutex_);
  return take_locked(lane, job);
}

bool WorkQueue::take(Lane*& lane, Job& job) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    // A lane being run may still get back into the ready list, so only quit when none runs.
    ready_cv_.wait(lock, [this] { return !ready_.empty() || (stopping_ && running_ == 0); });
    if (ready_.empty()) return false;
    if (take_locked(lane, job)) return true;
    ready_cv_.wait_for(lock, kRecheck);  // held back by the fair-share rule
  }
}

void WorkQueue::finished(Lane& lane) {
  std::unique_lock<std::mutex> lock(mutex_);
  --running_;
  const std::int64_t now = clock_();
  decay(lane, now);
  lane.usage_s += static_cast<double>(now - lane.started_ns) * 1e-9;
  lane.started_ns = 0;
  if (lane.jobs.empty()) {
    lane.scheduled = false;
    lock.unlock();
    // A worker held back for an under-share stream, or the drain at stop, may go on now.
    ready_cv_.notify_all();
    return;
  }
  ready_.push_back(&lane);
  lock.unlock();
  ready_cv_.notify_all();
}

void WorkQueue::forget(Lane& lane) {
  std::lock_guard<std::mutex> lock(mutex_);
  active_.erase(&lane);
}

void WorkQueue::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  ready_cv_.notify_all();
}

bool WorkQueue::idle(const Lane& lane) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !lane.scheduled && lane.jobs.empty();
}

int WorkQueue::depth(const Lane& lane) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(lane.jobs.size());
}

}  // namespace uvd::uvdd
