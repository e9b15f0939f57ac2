/// @file The client library refuses output messages whose declared counts exceed their bytes
/// before decoding them (issue 23, finding 12): 40-byte status_t, subgoals_t and task_list_t
/// messages declaring millions of elements cost a client gigabytes when lcm-gen's decode()
/// allocated what they declared. Real LCM (memq://) carries them to a real Client.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "tests/proto_lcm/wire_bytes.h"

namespace uvd::client {
namespace {

using proto::testing::encoded;
using proto::testing::put_int32;
using proto::testing::RawBytes;

// The peak resident memory of this process so far, MiB (ctest runs each test in its own).
double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

// `m`'s encoding with the int32 count that ends it (the last fixed field before its empty
// array, or its last field) set to `count`: 40-odd bytes that declare `count` elements.
template <typename Message>
std::vector<std::uint8_t> declaring(const Message& m, std::size_t count_from_end,
                                    std::int32_t count) {
  std::vector<std::uint8_t> bytes = encoded(m);
  put_int32(bytes, bytes.size() - count_from_end, count);
  return bytes;
}

TEST(HostileOutputs, CountsBeyondTheBytesAreRefusedBeforeDecodingAndCostNoMemory) {
  auto bus = bus::make_lcm_bus("memq://");
  std::vector<std::string> faults;
  bus->set_fault_handler([&](const bus::Received& r, const std::string& what) {
    faults.push_back(r.channel + ": " + what);
  });
  Client client(*bus, "HOSTILE_");
  int statuses = 0, lists = 0, task_lists = 0;
  client.on_status([&](const uvd::status_t&) { ++statuses; });
  client.on_subgoals([&](const uvd::subgoals_t&) { ++lists; });
  client.on_tasks([&](const uvd::task_list_t&) { ++task_lists; });

  // On main each of these took hundreds of MB in decode() (status: 2e6 streams of ~200 bytes,
  // ~400 MB; subgoals: 1e8 int32, 400 MB; task list: 2e6 tasks, ~270 MB).
  uvd::status_t status{};
  // num_streams is followed by streams_evicted and errors_suppressed.
  const auto status_bytes = declaring(status, 4 + 8 + 8, 2'000'000);
  uvd::subgoals_t subgoals{};
  subgoals.num_pages = 1;
  // num_subgoals is followed by num_missing, num_dropped and decompose_ms.
  const auto subgoals_bytes = declaring(subgoals, 4 + 4 + 4 + 8, 100'000'000);
  uvd::task_list_t tasks{};
  tasks.num_pages = 1;
  const auto tasks_bytes = declaring(tasks, 4, 2'000'000);  // num_tasks is last
  EXPECT_LT(status_bytes.size(), 100u);
  EXPECT_LT(subgoals_bytes.size(), 100u);
  EXPECT_LT(tasks_bytes.size(), 40u);

  const double peak_before = peak_rss_mib();
  const proto::Channels& ch = client.channels();
  for (int i = 0; i < 3; ++i) {
    bus->publish(ch.status, RawBytes{status_bytes});
    bus->publish(ch.subgoals, RawBytes{subgoals_bytes});
    bus->publish(ch.tasks, RawBytes{tasks_bytes});
    client.handle(50);
  }
  while (client.handle(50) > 0) {
  }
  const double peak_after = peak_rss_mib();
  std::printf("client peak RSS %.1f MiB before the hostile messages, %.1f MiB after\n", peak_before,
              peak_after);
  EXPECT_LT(peak_after - peak_before, 32.0);
  EXPECT_EQ(statuses, 0);
  EXPECT_EQ(lists, 0);
  EXPECT_EQ(task_lists, 0);

  // Each refusal names the type and the field.
  const auto named = [&](const std::string& what) {
    int n = 0;
    for (const auto& f : faults) n += f.find(what) != std::string::npos;
    return n;
  };
  EXPECT_EQ(named("HOSTILE_STATUS: cannot decode a status_t: num_streams: declares 2000000"), 3);
  EXPECT_EQ(named("HOSTILE_SUBGOALS: cannot decode a subgoals_t: num_subgoals: declares 100000000"),
            3);
  EXPECT_EQ(named("HOSTILE_TASKS: cannot decode a task_list_t: num_tasks: declares 2000000"), 3);

  // A good heartbeat and a good list still get through.
  status.daemon_id = "host:1";
  bus->publish(ch.status, status);
  EXPECT_EQ(client.wait_status().daemon_id, "host:1");
  tasks.num_tasks = 1;
  tasks.total_tasks = 1;
  uvd::task_info_t t{};
  t.id = "t1";
  tasks.tasks = {t};
  bus->publish(ch.tasks, tasks);
  const uvd::task_list_t list = client.wait_tasks();
  ASSERT_EQ(list.tasks.size(), 1u);
  EXPECT_EQ(list.tasks[0].id, "t1");
}

}  // namespace
}  // namespace uvd::client
