/// @file Several daemons on one bus (inside the private network namespace): two uvdd processes,
/// --shard 0/2 and 1/2 over one shared data directory, serve eight live streams between them;
/// every frame is answered exactly once, a task one recorded is followed on the other's
/// streams, and when one is killed `uvd monitor` reports its streams unserved while the other
/// shard's streams are served as before.

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "proto_lcm/shard.h"
#include "tests/e2e/e2e_fixture.h"

namespace uvd::e2e {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kShards = 2;
constexpr int kStreams = 8;

// The last snapshot `uvd monitor` printed (off a terminal, each ends with an empty line after
// its last daemon's block).
std::string last_snapshot(const std::string& text) {
  const auto end = text.rfind("\n\n\n");
  if (end == std::string::npos || end == 0) return text;
  const auto before = text.rfind("\n\n\n", end - 1);
  const auto begin = before == std::string::npos ? 0 : before + 3;
  return text.substr(begin, end + 1 - begin);
}

class Fleet : public E2e {
 protected:
  // Starts the daemon of shard `index` on the shared data directory.
  std::unique_ptr<Process> start_shard(int index) {
    const std::string name = "uvdd" + std::to_string(index);
    return std::make_unique<Process>(
        std::vector<std::string>{UVDD_BIN, "--lcm-url", kUrl, "--prefix", prefix_, "--data-dir",
                                 (dir_ / "data").string(), "--shard",
                                 std::to_string(index) + "/" + std::to_string(kShards),
                                 "--live-queue", "64", "--log-level", "info"},
        (dir_ / (name + ".log")).string());
  }

  // Waits until a heartbeat of every shard has been heard; returns the latest of each.
  static std::map<int, uvd::status_t> heartbeats(client::Client& client) {
    std::map<int, uvd::status_t> by_shard;
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (static_cast<int>(by_shard.size()) < kShards && Clock::now() < deadline) {
      try {
        const uvd::status_t s = client.wait_status(std::chrono::seconds(2));
        by_shard[s.shard_index] = s;
      } catch (const client::ClientError&) {
      }
    }
    return by_shard;
  }

  // Sends `frames` live frames on every stream, one round of all streams at a time, and
  // waits until every frame sent to a served stream got its goal (or 10 s passed).
  void send_rounds(client::Client& client, const std::vector<std::string>& streams,
                   const std::string& episode, int frames, std::size_t expected_goals) {
    for (int t = 0; t < frames; ++t) {
      for (const auto& stream : streams)
        client.send_frame(stream, episode, t, client::Role::kLive, scene(t % (3 * kStage)));
      client.handle(30);
    }
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    while (goals_.size() < expected_goals && Clock::now() < deadline) client.handle(50);
    client.handle(500);  // a duplicate would come now
  }

  // Goals received per (stream, episode, frame index).
  std::map<std::tuple<std::string, std::string, int>, int> goals_;
  std::vector<uvd::error_t> errors_;
};

TEST_F(Fleet, TwoShardsAnswerEveryFrameOnceAndAKilledShardsStreamsAreReportedUnserved) {
  std::vector<std::unique_ptr<Process>> daemons;
  for (int i = 0; i < kShards; ++i) daemons.push_back(start_shard(i));
  client::Client client({kUrl, prefix_});
  std::map<int, uvd::status_t> status = heartbeats(client);
  ASSERT_EQ(status.size(), 2u) << "both daemons up; logs in " << dir_;
  EXPECT_TRUE(status[0].answers_library);
  EXPECT_FALSE(status[1].answers_library);
  EXPECT_NE(status[0].daemon_id, status[1].daemon_id);

  // The library answers once: one task list per request.
  int lists = 0;
  client.on_tasks([&](const uvd::task_list_t&) { ++lists; });
  client.request_tasks();
  for (auto until = Clock::now() + std::chrono::seconds(1); Clock::now() < until;)
    client.handle(50);
  EXPECT_EQ(lists, 1);

  // Eight live streams; the demo is recorded on a stream of shard 1, so shard 0's streams
  // follow a task the other daemon stored (shared through the data directory).
  std::vector<std::string> streams;
  std::map<int, std::vector<std::string>> of_shard;
  for (int s = 0; s < kStreams; ++s) {
    streams.push_back("cam" + std::to_string(s));
    of_shard[proto::shard_of(streams.back(), kShards)].push_back(streams.back());
  }
  ASSERT_GE(of_shard[0].size(), 2u);
  ASSERT_GE(of_shard[1].size(), 2u);
  std::string demo_stream = "arm";
  while (proto::shard_of(demo_stream, kShards) != 1) demo_stream += "x";
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(
      run(cli("stream --frames " + demo + " --stream " + demo_stream + " --demo t --fps 60 --wait"))
          .first,
      0);

  client.on_error([&](const uvd::error_t& e) { errors_.push_back(e); });
  client.on_goal([&](const uvd::goal_t& g) { ++goals_[{g.stream, g.episode, g.frame_index}]; });
  for (const auto& stream : streams) client.follow_task(stream, "t");
  constexpr int kFrames = 30;
  send_rounds(client, streams, "both", kFrames, kStreams * kFrames);
  int answered_once = 0;
  for (const auto& stream : streams)
    for (int t = 0; t < kFrames; ++t) {
      const int n = goals_[{stream, "both", t}];
      EXPECT_EQ(n, 1) << stream << " frame " << t;
      answered_once += n == 1 ? 1 : 0;
    }
  EXPECT_EQ(answered_once, kStreams * kFrames);
  for (const auto& e : errors_) ADD_FAILURE() << "error " << e.code << ": " << e.text;

  // Each daemon reports its own shard's streams, and no other.
  status = heartbeats(client);
  for (const auto& [index, s] : status) {
    std::set<std::string> live;
    for (const auto& st : s.streams)
      if (st.stream != demo_stream) live.insert(st.stream);
    EXPECT_EQ(live, std::set<std::string>(of_shard[index].begin(), of_shard[index].end()))
        << "shard " << index;
    EXPECT_EQ(s.shard_count, kShards);
  }

  // A monitor watching the fleet; then shard 1 dies.
  const fs::path monitor_out = dir_ / "monitor.txt";
  Process monitor({UVD_BIN, "monitor", "--count", "14", "--lcm-url", kUrl, "--prefix", prefix_},
                  monitor_out.string());
  // Killed once the monitor has shown it (a slow start, e.g. under a sanitizer, must not let
  // the monitor miss it altogether).
  const auto shown = [&] {
    std::ifstream in(monitor_out);
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    return text.find("uvdd " + status[1].daemon_id) != std::string::npos;
  };
  for (const auto until = Clock::now() + std::chrono::seconds(15);
       !shown() && Clock::now() < until;)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(shown()) << "uvd monitor never showed shard 1; output in " << monitor_out;
  daemons[1]->signal(SIGKILL);
  daemons[1]->wait();

  goals_.clear();
  errors_.clear();
  send_rounds(client, streams, "after", kFrames, of_shard[0].size() * kFrames);
  for (const auto& stream : of_shard[0])
    for (int t = 0; t < kFrames; ++t)
      EXPECT_EQ((goals_[{stream, "after", t}]), 1) << stream << " frame " << t;
  for (const auto& stream : of_shard[1])
    for (int t = 0; t < kFrames; ++t)
      EXPECT_EQ((goals_[{stream, "after", t}]), 0) << stream << " frame " << t;
  for (const auto& e : errors_) ADD_FAILURE() << "error " << e.code << ": " << e.text;

  EXPECT_EQ(monitor.wait(), 0);
  std::ifstream in(monitor_out);
  const std::string snapshot = last_snapshot({std::istreambuf_iterator<char>(in), {}});
  // Shard 0 serving its streams; shard 1 silent, its streams unserved.
  EXPECT_NE(snapshot.find("uvdd " + status[0].daemon_id + "  shard 0/2, library"),
            std::string::npos)
      << snapshot;
  EXPECT_NE(snapshot.find("uvdd " + status[1].daemon_id + "  shard 1/2"), std::string::npos)
      << snapshot;
  const auto silent = snapshot.find("its streams are unserved:");
  ASSERT_NE(silent, std::string::npos) << snapshot;
  const std::string unserved = snapshot.substr(silent, snapshot.find('\n', silent) - silent);
  for (const auto& stream : of_shard[1])
    EXPECT_NE(unserved.find(" " + stream), std::string::npos) << unserved;
  for (const auto& stream : of_shard[0]) {
    EXPECT_EQ(unserved.find(" " + stream), std::string::npos) << unserved;
    EXPECT_NE(snapshot.find("\n" + stream + " "), std::string::npos) << snapshot;
  }
}

}  // namespace
}  // namespace uvd::e2e
