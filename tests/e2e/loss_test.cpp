/// @file Datagram loss over the real bus (inside the private network namespace): uvdd on one
/// LCM URL, the test and the uvd CLI on another, and lossy_relay between them dropping each
/// message with probability p in both directions (fixed seed). Demos report their gaps and are
/// stored, live streams keep getting goals, and every demo ends with its stored final list
/// because the client re-sends END_DEMO (and a lost BEGIN_DEMO or SET_TASK).

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "tests/e2e/e2e_fixture.h"

namespace uvd::e2e {
namespace {

// uvdd's side of the relay: another group and port than kUrl, where the test and the CLI are.
constexpr const char* kDaemonUrl = "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304";
constexpr int kDemoFrames = 3 * kStage;

struct Counts {
  int forwarded = 0;
  int dropped = 0;
  int sent() const { return forwarded + dropped; }
};

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Loss : public E2e, public ::testing::WithParamInterface<double> {
 protected:
  void TearDown() override {
    relay_.reset();
    E2e::TearDown();
  }

  // uvdd on kDaemonUrl and the relay between it and kUrl, dropping messages with `loss` and
  // those `lose` names (lossy_relay --lose NAME:INDEX).
  void start_behind_relay(double loss, const std::vector<std::string>& daemon_extra = {},
                          const std::vector<std::string>& lose = {}) {
    daemon_url_ = kDaemonUrl;
    start_daemon(daemon_extra);
    std::vector<std::string> argv = {LOSSY_RELAY_BIN,      "--clients", kUrl,    "--daemon",
                                     kDaemonUrl,           "--prefix",  prefix_, "--loss",
                                     std::to_string(loss), "--seed",    "1"};
    for (const std::string& message : lose) argv.insert(argv.end(), {"--lose", message});
    relay_ = std::make_unique<Process>(argv, relay_log().string());
    // Listening once it printed its first line; forwarding once a heartbeat crossed it. No
    // input goes through before the test's own, so the relay's counts are the test's.
    for (int i = 0; i < 100 && file_text(relay_log()).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    client::Client probe({kUrl, prefix_});
    for (int i = 0; i < 10; ++i) {
      try {
        probe.wait_status(std::chrono::milliseconds(1500));
        return;
      } catch (const client::ClientError&) {
      }
    }
    FAIL() << "nothing crossed lossy_relay; log in " << relay_log();
  }

  // Stops the relay; returns its counts by "direction channel" (channel without the prefix),
  // e.g. "to_daemon FRAME", and "direction total".
  std::map<std::string, Counts> stop_relay() {
    relay_->signal(SIGTERM);
    EXPECT_EQ(relay_->wait(), 0);
    relay_.reset();
    std::map<std::string, Counts> counts;
    std::ifstream log(relay_log());
    for (std::string line; std::getline(log, line);) {
      std::istringstream in(line);
      std::string direction, channel, forwarded_word, dropped_word;
      Counts c;
      if (!(in >> direction >> channel >> forwarded_word >> c.forwarded >> dropped_word >>
            c.dropped) ||
          forwarded_word != "forwarded")
        continue;
      if (channel.rfind(prefix_, 0) == 0) channel = channel.substr(prefix_.size());
      counts[direction + " " + channel] = c;
      std::cout << "  relay: " << line << "\n";
    }
    return counts;
  }

  // The uvd CLI on uvdd's own URL, bypassing the relay.
  std::string cli_direct(const std::string& args) const {
    return std::string(UVD_BIN) + " " + args + " --lcm-url '" + kDaemonUrl + "' --prefix " +
           prefix_;
  }

  // Streams the demo through the relay with `uvd stream --demo --wait`; returns the final list
  // it printed (ASSERTs that it exited 0). Its stderr goes to `stderr_file`.
  nlohmann::json stream_demo(const std::string& frames, const std::string& stream,
                             const std::string& episode, const fs::path& stderr_file) {
    const auto [rc, out] = run(cli("stream --frames " + frames + " --stream " + stream +
                                   " --demo " + episode + " --fps 60 --wait --timeout 20") +
                               " 2>" + stderr_file.string());
    EXPECT_EQ(rc, 0) << "uvd stream --demo " << episode << " failed; stderr in " << stderr_file;
    if (rc != 0) return {};
    return nlohmann::json::parse(out);
  }

  fs::path relay_log() const { return dir_ / "relay.log"; }

  std::unique_ptr<Process> relay_;
};

// How many times `uvd stream` said, on stderr (in `file`), that it sent BEGIN_DEMO again.
int begin_repeats(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find("BEGIN_DEMO was lost") != std::string::npos) ++n;
  return n;
}

// (a) A demo through the lossy relay: every lost frame is listed missing in the final list,
// which arrives (END_DEMO re-sent) and says the task is stored; uvdd has it. At 20 % loss the
// missing share of 120 frames is binomial around 0.2 (sd 0.037) and crosses the default
// --max-missing-fraction 0.25 in 7 % of runs, refusing the demo; above 0.5 in 5e-14.
TEST_P(Loss, DemoReportsItsGapsAndIsStored) {
  const double loss = GetParam();
  start_behind_relay(loss, {"--max-missing-fraction", "0.5"});
  const std::string frames = write_frames("demo", range(kDemoFrames));
  const fs::path stderr_file = dir_ / "stream_demo.err";
  const nlohmann::json list = stream_demo(frames, "cam0", "d", stderr_file);
  ASSERT_FALSE(list.is_null());
  const auto counts = stop_relay();

  EXPECT_TRUE(list.at("stored").get<bool>());
  const auto missing = list.at("missing_frames").get<std::vector<int>>();
  const int dropped = counts.at("to_daemon FRAME").dropped;
  // With the seed fixed the relay drops frames; by chance none would at 5 %: 0.95^120 = 0.2 %.
  EXPECT_GT(dropped, 0);
  // Every frame the relay dropped is missing; more only if BEGIN_DEMO was lost and re-sent
  // (the frames before the repeat were refused with no_demo).
  const int repeats = begin_repeats(stderr_file);
  if (repeats > 0)
    EXPECT_GE(static_cast<int>(missing.size()), dropped);
  else
    EXPECT_EQ(static_cast<int>(missing.size()), dropped);
  EXPECT_LT(static_cast<double>(missing.size()) / kDemoFrames, 0.5);

  client::Client direct({kDaemonUrl, prefix_});
  const uvd::subgoals_t stored = direct.fetch_task_subgoals("d");
  EXPECT_EQ(stored.missing_frames, missing);
  std::cout << "loss " << loss << ": " << missing.size() << " of " << kDemoFrames
            << " frames missing, " << dropped << " dropped by the relay; "
            << counts.at("to_daemon CONTROL").sent() - 1 - repeats
            << " END_DEMO sent, BEGIN_DEMO repeated " << repeats << " times\n";
}

// (b) A live stream through the lossy relay keeps getting goals: a goal needs its frame and its
// answer to cross, (1-p)^2 of the frames (0.90 at 5 %, 0.64 at 20 %); each bound is more than
// 4 sd below that for 240 frames. Goals keep coming to the end: the last 10 frames all lose
// theirs with (1-(1-p)^2)^10 < 4e-5.
TEST_P(Loss, LiveStreamKeepsGettingGoals) {
  const double loss = GetParam();
  start_behind_relay(loss);
  const std::string demo = write_frames("demo", range(kDemoFrames));
  ASSERT_EQ(
      run(cli_direct("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait")).first,
      0);
  constexpr int kLiveFrames = 2 * kDemoFrames;
  std::vector<int> ts(kLiveFrames);
  for (int i = 0; i < kLiveFrames; ++i) ts[i] = i % kDemoFrames;
  const std::string live = write_frames("live", ts);
  const fs::path goals_file = dir_ / "goals.jsonl";
  const auto [rc, out] =
      run(cli("stream --frames " + live + " --stream cam1 --live t --episode r --fps 30 --json " +
              goals_file.string() + " --timeout 2") +
          " 2>" + (dir_ / "stream_live.err").string());
  EXPECT_EQ(rc, 0);
  const auto counts = stop_relay();

  std::vector<int> goal_frames;
  std::ifstream in(goals_file);
  for (std::string line; std::getline(in, line);)
    goal_frames.push_back(nlohmann::json::parse(line).at("frame").get<int>());
  ASSERT_FALSE(goal_frames.empty());
  const double share = static_cast<double>(goal_frames.size()) / kLiveFrames;
  EXPECT_GE(share, loss < 0.1 ? 0.8 : 0.5);
  EXPECT_GE(goal_frames.back(), kLiveFrames - 10);
  // Every goal the relay forwarded arrived, and only those.
  EXPECT_EQ(static_cast<int>(goal_frames.size()), counts.at("to_clients GOAL").forwarded);
  std::cout << "loss " << loss << ": goals for " << goal_frames.size() << " of " << kLiveFrames
            << " frames (" << 100 * share << " %); " << counts.at("to_daemon FRAME").forwarded
            << " frames crossed\n";
}

INSTANTIATE_TEST_SUITE_P(FivePercentAndTwentyPercent, Loss, ::testing::Values(0.05, 0.20));

// (c) Recovery: at 20 % loss every one of 5 demos ends with its stored final list. With one
// END_DEMO and one wait, a demo's list arrives with 0.8 * 0.8 = 0.64 (and only if BEGIN_DEMO
// was not lost either: 0.51), so 5 in a row with 0.64^5 = 0.11 at best. Re-sending END_DEMO
// every second for up to 20 s fails only if all 20 tries lose END_DEMO or its answer:
// 0.36^20 = 1.3e-9 per demo.
TEST_F(Loss, EveryDemoEndsWithItsStoredListAtTwentyPercent) {
  constexpr int kDemos = 5;
  start_behind_relay(0.20, {"--max-missing-fraction", "0.5"});
  const std::string frames = write_frames("demo", range(kDemoFrames));
  std::vector<nlohmann::json> lists;
  for (int k = 0; k < kDemos; ++k) {
    const std::string id = "d" + std::to_string(k);
    lists.push_back(
        stream_demo(frames, "cam" + std::to_string(k), id, dir_ / ("stream_" + id + ".err")));
    ASSERT_FALSE(lists.back().is_null()) << "demo " << id << " got no final list";
    EXPECT_TRUE(lists.back().at("stored").get<bool>());
  }
  const auto counts = stop_relay();

  client::Client direct({kDaemonUrl, prefix_});
  for (int k = 0; k < kDemos; ++k) {
    const uvd::subgoals_t stored = direct.fetch_task_subgoals("d" + std::to_string(k));
    EXPECT_EQ(stored.missing_frames, lists[k].at("missing_frames").get<std::vector<int>>());
  }
  // Figures: the control messages through the relay are the probes, each demo's BEGIN_DEMO
  // (and its repeats) and its END_DEMOs.
  int begins = kDemos;
  for (int k = 0; k < kDemos; ++k)
    begins += begin_repeats(dir_ / ("stream_d" + std::to_string(k) + ".err"));
  const Counts control = counts.at("to_daemon CONTROL");
  std::cout << kDemos << " demos: " << control.sent() - begins << " END_DEMO sent, " << begins
            << " BEGIN_DEMO sent; " << control.dropped << " of all " << control.sent()
            << " control messages dropped\n";
}

// A long task's list comes in pages (1200 zigzag frames: ~720 subgoals, ~170 pages; see
// Hardening.ALongDemosSubgoalListArrivesInPagesOfOneDatagramEach). At 20 % loss an answer to
// GET_TASK has every page with 0.8^170 = 3e-17, so the client joins the list from the pages of
// repeated answers: a page is still missing after k requests with 0.36^k (request or page
// lost), all are there after 30 requests (30 s) with (1 - 0.36^30)^170 = 1 - 8e-12.
TEST_F(Loss, ALongTasksPagesAreJoinedFromRepeatedAnswersAtTwentyPercent) {
  start_behind_relay(0.20, many_subgoals_options());
  client::Client direct({kDaemonUrl, prefix_});
  const uvd::subgoals_t recorded = record_zigzag_demo(direct, "cam0", "long", 1200);
  ASSERT_TRUE(recorded.stored);

  client::Client behind_relay({kUrl, prefix_});
  const uvd::subgoals_t fetched =
      behind_relay.fetch_task_subgoals("long", std::chrono::seconds(60));
  const auto counts = stop_relay();
  EXPECT_EQ(fetched.subgoals, recorded.subgoals);
  EXPECT_EQ(fetched.budgets, recorded.budgets);
  EXPECT_EQ(fetched.embeddings, recorded.embeddings);
  EXPECT_EQ(fetched.thumbnails.size(), recorded.thumbnails.size());
  const Counts pages = counts.at("to_clients SUBGOALS");
  const Counts requests = counts.at("to_daemon CONTROL");
  EXPECT_GT(pages.dropped, 0);
  std::cout << recorded.num_subgoals << " subgoals: " << requests.sent() << " control messages ("
            << requests.dropped << " dropped), " << pages.sent() << " pages sent, " << pages.dropped
            << " dropped\n";
}

// One loss at a known place (no random loss): a lost END_DEMO and then a lost final list cost
// two repeats of END_DEMO, one second apart; the second repeat is answered from the stored
// task. No provisional lists, so the final list is the first message on SUBGOALS.
TEST_F(Loss, LostEndDemoAndLostFinalListAreAskedAgain) {
  start_behind_relay(0, {"--provisional-interval", "0"}, {"CONTROL:1", "SUBGOALS:0"});
  const std::string frames = write_frames("demo", range(kDemoFrames));
  const nlohmann::json list = stream_demo(frames, "cam0", "d", dir_ / "stream_demo.err");
  ASSERT_FALSE(list.is_null());
  EXPECT_TRUE(list.at("stored").get<bool>());
  EXPECT_TRUE(list.at("missing_frames").empty());
  const auto counts = stop_relay();
  EXPECT_EQ(counts.at("to_daemon CONTROL").forwarded, 3);  // BEGIN_DEMO, END_DEMO twice
  EXPECT_EQ(counts.at("to_daemon CONTROL").dropped, 1);
  EXPECT_EQ(counts.at("to_clients SUBGOALS").forwarded, 1);
  EXPECT_EQ(counts.at("to_clients SUBGOALS").dropped, 1);
  EXPECT_NE(file_text(dir_ / "uvdd.log").find("END_DEMO 'd' repeated"), std::string::npos);
}

// A refused demo is not kept, so when its final list is lost, the repeated END_DEMO gets
// no_demo: the client names the refusal that came before instead.
TEST_F(Loss, RefusedDemoWhoseListWasLostNamesTheRefusal) {
  // One lost frame of 120 (0.8 %) is more than a missing fraction of 0.005 allows.
  start_behind_relay(0, {"--provisional-interval", "0", "--max-missing-fraction", "0.005"},
                     {"FRAME:5", "SUBGOALS:0"});
  const std::string frames = write_frames("demo", range(kDemoFrames));
  const fs::path stderr_file = dir_ / "stream_demo.err";
  const auto [rc, out] = run(
      cli("stream --frames " + frames + " --stream cam0 --demo d --fps 60 --wait --timeout 20") +
      " 2>" + stderr_file.string());
  EXPECT_NE(rc, 0);
  EXPECT_TRUE(out.empty()) << out;
  const std::string err = file_text(stderr_file);
  EXPECT_NE(err.find("demo_incomplete: demo refused, not stored: 1 of 120 frames"),
            std::string::npos)
      << err;
  stop_relay();
}

// A lost BEGIN_DEMO: the first frames get no_demo, `uvd stream` sends BEGIN_DEMO again, and
// the demo is stored with the frames before the repeat listed missing.
TEST_F(Loss, LostBeginDemoIsSentAgain) {
  start_behind_relay(0, {}, {"CONTROL:0"});
  const std::string frames = write_frames("demo", range(kDemoFrames));
  const fs::path stderr_file = dir_ / "stream_demo.err";
  const nlohmann::json list = stream_demo(frames, "cam0", "d", stderr_file);
  ASSERT_FALSE(list.is_null());
  EXPECT_TRUE(list.at("stored").get<bool>());
  EXPECT_EQ(begin_repeats(stderr_file), 1);
  const auto missing = list.at("missing_frames").get<std::vector<int>>();
  // The frames sent before the repeat: a few at 60 Hz, as the first no_demo comes back within
  // milliseconds.
  ASSERT_FALSE(missing.empty());
  EXPECT_LE(missing.size(), 10u);
  for (std::size_t i = 0; i < missing.size(); ++i) EXPECT_EQ(missing[i], static_cast<int>(i));
  const auto counts = stop_relay();
  EXPECT_EQ(counts.at("to_daemon CONTROL").forwarded, 2);  // BEGIN_DEMO again, END_DEMO
  std::cout << "BEGIN_DEMO lost: " << missing.size() << " frames sent before its repeat\n";
}

// A lost SET_TASK: it is confirmed (following_t), so `uvd stream` sends it again before any live
// frame goes out, and every frame gets its goal.
TEST_F(Loss, LostSetTaskIsSentAgain) {
  start_behind_relay(0, {}, {"CONTROL:0"});
  const std::string demo = write_frames("demo", range(kDemoFrames));
  ASSERT_EQ(
      run(cli_direct("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait")).first,
      0);
  const fs::path goals_file = dir_ / "goals.jsonl";
  const fs::path stderr_file = dir_ / "stream_live.err";
  const auto [rc, out] =
      run(cli("stream --frames " + demo + " --stream cam1 --live t --episode r --fps 30 --json " +
              goals_file.string() + " --timeout 2") +
          " 2>" + stderr_file.string());
  EXPECT_EQ(rc, 0) << file_text(stderr_file);
  std::vector<int> goal_frames;
  std::ifstream in(goals_file);
  for (std::string line; std::getline(in, line);)
    goal_frames.push_back(nlohmann::json::parse(line).at("frame").get<int>());
  ASSERT_FALSE(goal_frames.empty());
  EXPECT_EQ(goal_frames.front(), 0);  // no frame went before the task was confirmed
  EXPECT_EQ(static_cast<int>(goal_frames.size()), kDemoFrames);
  const auto counts = stop_relay();
  EXPECT_EQ(counts.at("to_daemon CONTROL").forwarded, 1);  // the repeated SET_TASK
  EXPECT_EQ(counts.at("to_clients FOLLOWING").forwarded, 1);
}

// Issue 23, finding 14: `uvd tasks list` sent LIST_TASKS once and failed when it or its answer
// was lost (2 of 5 runs at 20 % loss). Its first LIST_TASKS is lost here: it is sent again
// within --timeout, and the list (the one task recorded directly) is printed.
TEST_F(Loss, LostListTasksIsSentAgain) {
  start_behind_relay(0, {}, {"CONTROL:0"});
  const std::string demo = write_frames("demo", range(kDemoFrames));
  ASSERT_EQ(
      run(cli_direct("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait")).first,
      0);
  const fs::path stderr_file = dir_ / "tasks_list.err";
  const auto [rc, out] = run(cli("tasks list --json --timeout 3") + " 2>" + stderr_file.string());
  ASSERT_EQ(rc, 0) << file_text(stderr_file);
  const nlohmann::json list = nlohmann::json::parse(out);
  ASSERT_EQ(list.size(), 1u) << out;
  EXPECT_EQ(list.at(0).at("id"), "t");
  const auto counts = stop_relay();
  EXPECT_EQ(counts.at("to_daemon CONTROL").dropped, 1);
  EXPECT_GE(counts.at("to_daemon CONTROL").forwarded, 1);  // LIST_TASKS again
}

}  // namespace
}  // namespace uvd::e2e
