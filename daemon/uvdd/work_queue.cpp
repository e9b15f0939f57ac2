/// @file WorkQueue.

#include "daemon/uvdd/work_queue.h"

namespace uvd::uvdd {
namespace {

bool is_demo(const Job& job) {
  const auto* frame = std::get_if<FrameJob>(&job);
  return frame != nullptr && frame->frame.role == uvd::frame_t::ROLE_DEMO;
}

bool is_live(const Job& job) { return std::holds_alternative<FrameJob>(job) && !is_demo(job); }

}  // namespace

WorkQueue::WorkQueue(int live_capacity, int demo_capacity)
    : live_capacity_(live_capacity), demo_capacity_(demo_capacity) {}

PushResult WorkQueue::push(Lane& lane, Job job) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stopping_) return PushResult::kRejectedStopping;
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

bool WorkQueue::take(Lane*& lane, Job& job) {
  std::unique_lock<std::mutex> lock(mutex_);
  // A lane being run may still get back into the ready list, so only quit when none runs.
  ready_cv_.wait(lock, [this] { return !ready_.empty() || (stopping_ && running_ == 0); });
  if (ready_.empty()) return false;
  ++running_;
  lane = ready_.front();
  ready_.pop_front();
  job = std::move(lane->jobs.front());
  lane->jobs.pop_front();
  if (is_demo(job)) {
    --lane->demo_frames;
  } else if (is_live(job)) {
    --lane->live_frames;
  }
  return true;
}

void WorkQueue::finished(Lane& lane) {
  std::unique_lock<std::mutex> lock(mutex_);
  --running_;
  if (lane.jobs.empty()) {
    lane.scheduled = false;
    const bool wake_all = stopping_ && running_ == 0;
    lock.unlock();
    if (wake_all) ready_cv_.notify_all();
    return;
  }
  ready_.push_back(&lane);
  lock.unlock();
  ready_cv_.notify_one();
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
