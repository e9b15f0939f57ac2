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

std::int64_t job_bytes(const Job& job) {
  if (const auto* frame = std::get_if<FrameJob>(&job)) {
    std::int64_t bytes = static_cast<std::int64_t>(frame->frame.image.data.size());
    if (frame->given)
      bytes += static_cast<std::int64_t>(frame->given->values.size()) *
               static_cast<std::int64_t>(sizeof(float));
    return bytes;
  }
  std::int64_t bytes = 0;
  for (const auto& image : std::get<ControlJob>(job).control.subgoal_images)
    bytes += static_cast<std::int64_t>(image.data.size());
  return bytes;
}

WorkQueue::WorkQueue(int live_capacity, int demo_capacity, int workers, Clock clock,
                     std::int64_t byte_capacity)
    : live_capacity_(live_capacity),
      demo_capacity_(demo_capacity),
      byte_capacity_(byte_capacity),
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
  const std::int64_t bytes = job_bytes(job);
  const auto over_bytes = [&] { return lane.bytes + bytes > byte_capacity_; };
  if (is_demo(job)) {
    if (lane.demo_frames >= demo_capacity_) return PushResult::kRejectedFull;
    if (over_bytes()) return PushResult::kRejectedBytes;
    ++lane.demo_frames;
  } else if (is_live(job)) {
    // Newest wins: drop the oldest waiting live frames until this one fits.
    for (auto it = lane.jobs.begin();
         it != lane.jobs.end() && (lane.live_frames >= live_capacity_ || over_bytes());) {
      if (!is_live(*it)) {
        ++it;
        continue;
      }
      lane.bytes -= job_bytes(*it);
      bytes_ -= job_bytes(*it);
      it = lane.jobs.erase(it);
      --lane.live_frames;
      result = PushResult::kQueuedDroppedOldest;
    }
    if (over_bytes()) return PushResult::kRejectedBytes;
    ++lane.live_frames;
  }
  lane.bytes += bytes;
  bytes_ += bytes;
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
  lane->bytes -= job_bytes(job);
  bytes_ -= job_bytes(job);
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

void WorkQueue::discard(Lane& lane) {
  for (const Job& job : lane.jobs) {
    ++discarded_;
    discarded_demo_ += is_demo(job);
  }
  lane.jobs.clear();
  lane.live_frames = 0;
  lane.demo_frames = 0;
  bytes_ -= lane.bytes;
  lane.bytes = 0;
}

void WorkQueue::discard_if_late(std::int64_t now, Lane* also) {
  if (!stopping_ || now < discard_at_ns_) return;
  for (Lane* lane : ready_) {
    discard(*lane);
    lane->scheduled = false;
  }
  ready_.clear();
  if (also != nullptr) discard(*also);
}

bool WorkQueue::take(Lane*& lane, Job& job) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    discard_if_late(clock_());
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
  discard_if_late(now, &lane);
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

void WorkQueue::stop(std::int64_t grace_ns) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    const std::int64_t now = clock_();
    discard_at_ns_ = grace_ns >= kUnbounded - now ? kUnbounded : now + grace_ns;
  }
  ready_cv_.notify_all();
}

std::pair<std::int64_t, std::int64_t> WorkQueue::discarded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {discarded_, discarded_demo_};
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
