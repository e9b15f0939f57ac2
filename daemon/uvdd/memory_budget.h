#pragma once
/// @file One memory budget (--max-memory) over what uvdd holds for its senders: the jobs waiting
/// in the queues, the demos being recorded and the loaded tasks. A demo being recorded counts
/// kDemoCopies times what it holds, since ending it copies it for a moment (the task record, its
/// encoded bytes, the loaded matrix), and so do the queued jobs, which join their demos: so every
/// open demo can end within the budget. New demos are
/// admitted only while less than half of the budget is in use, frames of open demos while less
/// than three quarters is; live frames (bounded by count per stream) are always served. The rest
/// is left for what the budget does not count (decoding, LCM's buffers, the heap's slack).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace uvd::uvdd {

/// What uvdd holds for its senders now, bytes.
struct MemoryUse {
  std::int64_t queued = 0;  ///< Jobs waiting (WorkQueue::bytes()).
  std::int64_t demos = 0;   ///< Demos being recorded or ended (ActiveDemos::bytes()).
  std::int64_t tasks = 0;   ///< Loaded tasks (TaskStore::loaded_bytes()).
  /// What the budget counts: queued jobs and demos kDemoCopies times, loaded tasks once.
  std::int64_t counted() const;
};

/// The budget. Thread-safe if `measure` is.
class MemoryBudget {
 public:
  /// Times a demo's (and a queued job's) bytes are counted: itself and the three copies its
  /// end makes.
  static constexpr int kDemoCopies = 4;
  /// New demos are admitted while the counted use is below this share of the budget.
  static constexpr double kNewDemoShare = 0.5;
  /// Frames of open demos are admitted while it is below this share.
  static constexpr double kDemoFrameShare = 0.75;

  /// `max_bytes` > 0; `measure` says what is held now (called on every admission).
  MemoryBudget(std::int64_t max_bytes, std::function<MemoryUse()> measure);

  /// Why a new demo is refused now, or nothing if it is admitted.
  std::optional<std::string> new_demo_refusal() const;
  /// Why a frame of an open demo is refused now, or nothing if it is admitted.
  std::optional<std::string> demo_frame_refusal() const;
  /// What is held now.
  MemoryUse use() const { return measure_(); }
  /// The budget, bytes.
  std::int64_t max_bytes() const { return max_bytes_; }

 private:
  std::optional<std::string> refusal(double share, const char* what) const;

  std::int64_t max_bytes_;
  std::function<MemoryUse()> measure_;
};

/// What limits this process's memory, bytes (nullopt: no limit, or unknown).
struct MemoryLimits {
  std::optional<std::int64_t> physical;       ///< The machine's memory (sysconf).
  std::optional<std::int64_t> cgroup;         ///< Its cgroup's or an ancestor's, the least.
  std::optional<std::int64_t> address_space;  ///< RLIMIT_AS.
  std::optional<std::int64_t> data;           ///< RLIMIT_DATA.
};

/// The limits of this process now: the physical memory, the cgroup's (v2 memory.max, v1
/// memory.limit_in_bytes, of its own cgroup or an ancestor as /proc/self/cgroup names them
/// under /sys/fs/cgroup) and the soft rlimits.
MemoryLimits memory_limits();

/// The default --max-memory under `limits`: half of the least of them, at least 256 MiB (8 GiB
/// is taken for a machine that says nothing).
std::int64_t default_max_memory(const MemoryLimits& limits);
/// default_max_memory(memory_limits()).
std::int64_t default_max_memory();

/// `configured` (--max-memory) if it is not 0, else default_max_memory().
std::int64_t effective_max_memory(std::int64_t configured);

}  // namespace uvd::uvdd
