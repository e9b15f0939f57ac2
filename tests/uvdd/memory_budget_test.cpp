/// @file MemoryBudget: what it counts, the shares it admits new demos and demo frames up to, and
/// the default budget of a machine.

#include "daemon/uvdd/memory_budget.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <string>

namespace uvd::uvdd {
namespace {

constexpr std::int64_t kMiB = std::int64_t{1} << 20;
constexpr std::int64_t kGiB = std::int64_t{1} << 30;

TEST(MemoryBudget, CountsQueuedJobsAndDemosForTheCopiesOfTheirEndAndTasksOnce) {
  EXPECT_EQ((MemoryUse{1, 10, 100}.counted()), 4 * 1 + 4 * 10 + 100);
}

TEST(MemoryBudget, RefusesNewDemosPastHalfAndDemoFramesPastThreeQuarters) {
  MemoryUse use;
  const MemoryBudget budget(100 * kMiB, [&] { return use; });
  use.tasks = 49 * kMiB;
  EXPECT_EQ(budget.new_demo_refusal(), std::nullopt);
  use.tasks = 50 * kMiB;
  const std::optional<std::string> demo = budget.new_demo_refusal();
  ASSERT_TRUE(demo.has_value());
  EXPECT_NE(demo->find("demo refused"), std::string::npos) << *demo;
  EXPECT_NE(demo->find("max-memory = 100 MiB"), std::string::npos) << *demo;
  EXPECT_NE(demo->find("50%"), std::string::npos) << *demo;
  EXPECT_EQ(budget.demo_frame_refusal(), std::nullopt);
  use.demos = 6 * kMiB;  // counted 24 MiB: 74 in all
  EXPECT_EQ(budget.demo_frame_refusal(), std::nullopt);
  use.queued = kMiB / 4;  // counted 1 MiB: 75
  const std::optional<std::string> frame = budget.demo_frame_refusal();
  ASSERT_TRUE(frame.has_value());
  EXPECT_NE(frame->find("frame dropped"), std::string::npos) << *frame;
  EXPECT_NE(frame->find("75%"), std::string::npos) << *frame;
}

TEST(MemoryBudget, TheDefaultIsHalfOfTheLeastLimit) {
  EXPECT_EQ(default_max_memory(MemoryLimits{16 * kGiB, std::nullopt, std::nullopt, std::nullopt}),
            8 * kGiB);
  EXPECT_EQ(default_max_memory(MemoryLimits{16 * kGiB, 4 * kGiB, 6 * kGiB, std::nullopt}),
            2 * kGiB);
  EXPECT_EQ(default_max_memory(MemoryLimits{16 * kGiB, std::nullopt, 3 * kGiB, 5 * kGiB}),
            3 * kGiB / 2);
  EXPECT_EQ(default_max_memory(MemoryLimits{16 * kGiB, std::nullopt, std::nullopt, kGiB}),
            kGiB / 2);
  EXPECT_EQ(default_max_memory(MemoryLimits{}), 4 * kGiB);  // nothing known: 8 GiB taken
  EXPECT_EQ(default_max_memory(MemoryLimits{100 * kMiB, std::nullopt, std::nullopt, std::nullopt}),
            256 * kMiB);  // the least default
  EXPECT_EQ(effective_max_memory(123 * kMiB), 123 * kMiB);
  EXPECT_EQ(effective_max_memory(0), default_max_memory());
}

TEST(MemoryBudget, ThisMachinesLimitsAreRead) {
  const MemoryLimits limits = memory_limits();
  ASSERT_TRUE(limits.physical.has_value());
  EXPECT_EQ(*limits.physical,
            static_cast<std::int64_t>(::sysconf(_SC_PHYS_PAGES)) * ::sysconf(_SC_PAGESIZE));
  struct rlimit as {};
  ASSERT_EQ(::getrlimit(RLIMIT_AS, &as), 0);
  EXPECT_EQ(limits.address_space.has_value(), as.rlim_cur != RLIM_INFINITY);
  EXPECT_GT(limits.cgroup.value_or(1), 0);
}

}  // namespace
}  // namespace uvd::uvdd
