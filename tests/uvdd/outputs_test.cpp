/// @file Outputs over a memq:// bus: every output on its own channel, errors counted and
/// published with all their fields.

#include "daemon/uvdd/outputs.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "uvd/error_t.hpp"

namespace uvd::uvdd {
namespace {

// Every message published on the output channels, decoded as the type each channel carries.
struct Recorder {
  std::map<std::string, std::vector<std::string>> streams_by_channel;  // the `stream` fields
  std::vector<uvd::error_t> errors;
  std::vector<std::string> faults;  // messages that did not decode as their channel's type
  std::vector<bus::Subscription> subscriptions;  // held for the recorder's lifetime

  Recorder(bus::Bus& bus, const proto::Channels& channels) {
    bus.set_fault_handler([this](const bus::Received& where, const std::string& what) {
      faults.push_back(where.channel + ": " + what);
    });
    listen<uvd::embedding_t>(bus, channels.embedding);
    listen<uvd::subgoals_t>(bus, channels.subgoals);
    listen<uvd::goal_t>(bus, channels.goal);
    listen<uvd::status_t>(bus, channels.status);
    listen<uvd::task_list_t>(bus, channels.tasks);
    listen<uvd::error_t>(bus, channels.error);
  }

  template <typename Message>
  void listen(bus::Bus& bus, const std::string& channel) {
    subscriptions.push_back(
        bus.subscribe<Message>(channel, [this](const Message& m, const bus::Received& where) {
          streams_by_channel[where.channel].push_back(stream_of(m));
          if constexpr (std::is_same_v<Message, uvd::error_t>) errors.push_back(m);
        }));
  }

  template <typename Message>
  static std::string stream_of(const Message& m) {
    if constexpr (std::is_same_v<Message, uvd::status_t>) {
      return m.encoder;  // a heartbeat has no stream; the test marks it by its encoder field
    } else if constexpr (std::is_same_v<Message, uvd::task_list_t>) {
      return std::to_string(m.num_tasks);
    } else {
      return m.stream;
    }
  }
};

void pump(bus::Bus& bus) {
  while (bus.handle(50) > 0) {
  }
}

TEST(Outputs, EachOutputGoesOutOnItsOwnChannel) {
  auto bus = bus::make_lcm_bus("memq://");
  Outputs outputs(*bus, proto::Channels("T_"));
  EXPECT_EQ(outputs.channels().goal, "T_GOAL");
  Recorder recorder(*bus, outputs.channels());

  uvd::embedding_t embedding{};
  embedding.stream = "e";
  outputs.embedding(embedding);
  uvd::subgoals_t subgoals{};
  subgoals.stream = "s";
  outputs.subgoals(subgoals);
  uvd::goal_t goal{};
  goal.stream = "g";
  outputs.goal(goal);
  uvd::status_t status{};
  status.encoder = "h";
  outputs.status(status);
  uvd::task_list_t tasks{};
  tasks.num_tasks = 0;
  outputs.tasks(tasks);
  pump(*bus);

  EXPECT_EQ(recorder.faults, std::vector<std::string>{});
  const std::map<std::string, std::vector<std::string>> expected = {
      {"T_EMBEDDING", {"e"}}, {"T_SUBGOALS", {"s"}}, {"T_GOAL", {"g"}},
      {"T_STATUS", {"h"}},    {"T_TASKS", {"0"}},
  };
  EXPECT_EQ(recorder.streams_by_channel, expected);
  EXPECT_EQ(outputs.errors(), 0);
}

TEST(Outputs, ErrorsAreCountedAndPublishedWithTheirFields) {
  auto bus = bus::make_lcm_bus("memq://");
  Outputs outputs(*bus, proto::Channels("T_"));
  Recorder recorder(*bus, outputs.channels());

  const std::int64_t before = bus::now_utime();
  outputs.error({"cam0", "ep1", 7, "T_FRAME"}, ErrorCode::kDecodeFailed, "jpeg: corrupt");
  outputs.error({"cam1", "", -1, "T_CONTROL"}, ErrorCode::kUnknownTask, "task_id: no task 'x'");
  outputs.error({"", "", -1, "T_FRAME"}, ErrorCode::kMalformedMessage, "cannot decode a frame_t");
  const std::int64_t after = bus::now_utime();
  EXPECT_EQ(outputs.errors(), 3);
  pump(*bus);

  EXPECT_EQ(recorder.faults, std::vector<std::string>{});
  ASSERT_EQ(recorder.errors.size(), 3u);
  const uvd::error_t& first = recorder.errors[0];
  EXPECT_EQ(first.stream, "cam0");
  EXPECT_EQ(first.episode, "ep1");
  EXPECT_EQ(first.frame_index, 7);
  EXPECT_EQ(first.channel, "T_FRAME");
  EXPECT_EQ(first.code, "decode_failed");
  EXPECT_EQ(first.text, "jpeg: corrupt");
  EXPECT_GE(first.utime, before);
  EXPECT_LE(first.utime, after);
  const uvd::error_t& second = recorder.errors[1];
  EXPECT_EQ(second.stream, "cam1");
  EXPECT_EQ(second.episode, "");
  EXPECT_EQ(second.frame_index, -1);
  EXPECT_EQ(second.channel, "T_CONTROL");
  EXPECT_EQ(second.code, "unknown_task");
  EXPECT_EQ(second.text, "task_id: no task 'x'");
  EXPECT_EQ(recorder.errors[2].code, "malformed_message");
  // Errors go out on the error channel only.
  EXPECT_EQ(recorder.streams_by_channel,
            (std::map<std::string, std::vector<std::string>>{{"T_ERROR", {"cam0", "cam1", ""}}}));
}

}  // namespace
}  // namespace uvd::uvdd
