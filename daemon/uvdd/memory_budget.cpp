/// @file MemoryBudget and the default budget of this machine.

#include "daemon/uvdd/memory_budget.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace uvd::uvdd {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;
// What default_max_memory() takes when the machine does not say, and its least.
constexpr std::int64_t kUnknownMemory = std::int64_t{8} << 30;
constexpr std::int64_t kSmallestDefault = std::int64_t{256} << 20;

double mib(std::int64_t bytes) { return static_cast<double>(bytes) / kMiB; }

// The number in a cgroup limit file, if it holds one ("max" and a missing file say none).
std::optional<std::int64_t> read_limit(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::int64_t value = 0;
  if (in >> value && value > 0) return value;
  return std::nullopt;
}

// The least memory limit of this process's cgroup and its ancestors (v2 memory.max, v1
// memory.limit_in_bytes), as /proc/self/cgroup names it under /sys/fs/cgroup.
std::optional<std::int64_t> cgroup_limit() {
  std::optional<std::int64_t> least;
  const auto take = [&](std::filesystem::path dir, const char* file) {
    for (;;) {
      if (auto limit = read_limit(dir / file)) least = std::min(least.value_or(*limit), *limit);
      if (dir == "/sys/fs/cgroup" || dir == "/sys/fs/cgroup/memory" || !dir.has_parent_path())
        return;
      dir = dir.parent_path();
    }
  };
  std::ifstream cgroups("/proc/self/cgroup");
  for (std::string line; std::getline(cgroups, line);) {
    // "0::/path" (v2) or "N:controller,...:/path" (v1).
    const auto first = line.find(':');
    const auto second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    const std::string relative = path.substr(std::min(path.size(), path.find_first_not_of('/')));
    const auto under = [&](const char* root) {
      return relative.empty() ? std::filesystem::path(root)
                              : std::filesystem::path(root) / relative;
    };
    if (controllers.empty())
      take(under("/sys/fs/cgroup"), "memory.max");
    else if (("," + controllers + ",").find(",memory,") != std::string::npos)
      take(under("/sys/fs/cgroup/memory"), "memory.limit_in_bytes");
  }
  return least;
}

// An rlimit's soft value, if it is finite.
std::optional<std::int64_t> rlimit(int resource) {
  struct rlimit limit {};
  if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return std::nullopt;
  return static_cast<std::int64_t>(
      std::min<rlim_t>(limit.rlim_cur, std::numeric_limits<std::int64_t>::max()));
}

}  // namespace

std::int64_t MemoryUse::counted() const {
  return MemoryBudget::kDemoCopies * (queued + demos) + tasks;
}

MemoryBudget::MemoryBudget(std::int64_t max_bytes, std::function<MemoryUse()> measure)
    : max_bytes_(max_bytes), measure_(std::move(measure)) {}

std::optional<std::string> MemoryBudget::refusal(double share, const char* what) const {
  const MemoryUse use = measure_();
  const auto limit = static_cast<std::int64_t>(share * static_cast<double>(max_bytes_));
  if (use.counted() < limit) return std::nullopt;
  return fmt::format(
      "{}: uvdd holds {:.1f} MiB of max-memory = {:.0f} MiB (queued {:.1f} and open demos {:.1f}, "
      "counted {} times for the copies a demo's end makes, loaded tasks {:.1f}), over the {:.0f}% "
      "it admits them up to",
      what, mib(use.counted()), mib(max_bytes_), mib(use.queued), mib(use.demos), kDemoCopies,
      mib(use.tasks), 100 * share);
}

std::optional<std::string> MemoryBudget::new_demo_refusal() const {
  return refusal(kNewDemoShare, "demo refused, not recorded");
}

std::optional<std::string> MemoryBudget::demo_frame_refusal() const {
  return refusal(kDemoFrameShare, "frame dropped, reported missing in the subgoal list");
}

MemoryLimits memory_limits() {
  MemoryLimits limits;
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page_size > 0) limits.physical = static_cast<std::int64_t>(pages) * page_size;
  limits.cgroup = cgroup_limit();
  limits.address_space = rlimit(RLIMIT_AS);
  limits.data = rlimit(RLIMIT_DATA);
  return limits;
}

std::int64_t default_max_memory(const MemoryLimits& limits) {
  std::optional<std::int64_t> least;
  for (const std::optional<std::int64_t>& limit :
       {limits.physical, limits.cgroup, limits.address_space, limits.data})
    if (limit) least = std::min(least.value_or(*limit), *limit);
  return std::max(least.value_or(kUnknownMemory) / 2, kSmallestDefault);
}

std::int64_t default_max_memory() { return default_max_memory(memory_limits()); }

std::int64_t effective_max_memory(std::int64_t configured) {
  return configured > 0 ? configured : default_max_memory();
}

}  // namespace uvd::uvdd
