/// @file Memory benchmark (not part of ctest), issue 23 finding 7: many demos of large
/// embeddings at once from a hostile sender while a good stream follows a task. Starts the
/// daemon command given after `--` (e.g. `prlimit --as=3221225472 build/bin/uvdd`, to run it as
/// on a machine with that much memory) with its own prefix and data directory, records a small
/// task and makes the good stream (30 Hz, its own thread and LCM) follow it, then sends DEMOS
/// demos of DIM-d embeddings at RATE frames a second each for SECONDS. Prints one line: the
/// daemon's peak resident memory, its errors by code, the good stream's goals and latency
/// (p50/p99 of goal_t.latency_us, and of sending to receipt), the longest heartbeat gap, and
/// whether the daemon was still running. Run inside tests/e2e/netns_run.sh:
///   tests/e2e/netns_run.sh build/bin/bench_memory --label mine --demos 20 --rate 230
///       --dim 8192 --seconds 30 -- prlimit --as=3221225472 build/bin/uvdd   (one line)

#include <signal.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/lcm_url.h"
#include "tests/e2e/process.h"
#include "tests/fixtures/test_media.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kUrl = uvd::proto::kBuiltinLcmUrl;
constexpr int kStage = 40;

cv::Mat scene(int t) { return uvd::encode::testing::scene_frame(t, kStage, 160, 120); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * v.size()))];
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_memory: many large demos at once against a daemon (issue 23, finding 7)"};
  std::string label = "uvdd";
  int demos = 20;
  double rate = 230;
  int dim = 8192;
  double seconds = 30;
  std::vector<std::string> daemon_command;
  app.add_option("--label", label, "name printed with the figures");
  app.add_option("--demos", demos, "demos sent at once")->check(CLI::Range(1, 1000));
  app.add_option("--rate", rate, "frames per second of each demo")->check(CLI::Range(1.0, 1e5));
  app.add_option("--dim", dim, "embedding size")->check(CLI::Range(1, 65536));
  app.add_option("--seconds", seconds, "how long the demos are sent")
      ->check(CLI::Range(1.0, 600.0));
  app.add_option("daemon", daemon_command, "the daemon command (after --)")->required();
  CLI11_PARSE(app, argc, argv);

  const std::string prefix = "BENCHMEM" + std::to_string(::getpid()) + "_";
  const fs::path dir = fs::temp_directory_path() / ("uvd_bench_memory_" + prefix);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> argv_daemon = daemon_command;
  argv_daemon.insert(argv_daemon.end(), {"--lcm-url", kUrl, "--prefix", prefix, "--data-dir",
                                         (dir / "data").string(), "--log-level", "warn"});
  uvd::e2e::Process daemon(argv_daemon, (dir / "uvdd.log").string());

  // The good stream's task, recorded and followed from this (the good) thread.
  uvd::client::Client good({kUrl, prefix});
  for (int i = 0;; ++i) {
    good.request_tasks();
    try {
      good.wait_tasks(std::chrono::milliseconds(200));
      break;
    } catch (const uvd::client::ClientError&) {
      if (i == 50) {
        std::fprintf(stderr, "the daemon did not come up; log in %s\n", (dir / "uvdd.log").c_str());
        return 1;
      }
    }
  }
  good.begin_demo("cam0", "t");
  for (int t = 0; t < 3 * kStage; ++t) {
    good.send_frame("cam0", "t", t, uvd::client::Role::kDemo, scene(t));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!good.finish_demo("cam0", "t", 3 * kStage).stored) return 1;
  good.follow_task("good", "t");

  std::map<std::string, int> errors;  // by code
  std::vector<double> latency_ms;     // goal_t.latency_us
  std::vector<double> round_trip_ms;  // send to receipt here
  std::map<int, Clock::time_point> sent_at;
  std::vector<Clock::time_point> heartbeats;
  good.on_error([&](const uvd::error_t& e) { ++errors[e.code]; });
  good.on_goal([&](const uvd::goal_t& g) {
    if (g.stream != "good") return;
    latency_ms.push_back(static_cast<double>(g.latency_us) / 1000.0);
    if (const auto it = sent_at.find(g.frame_index); it != sent_at.end())
      round_trip_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - it->second).count());
  });
  uvd::stream_status_t good_status{};  // the good stream's counters in the last heartbeat
  good.on_status([&](const uvd::status_t& status) {
    heartbeats.push_back(Clock::now());
    for (const auto& st : status.streams)
      if (st.stream == "good") good_status = st;
  });

  // The hostile sender: its own thread and LCM.
  std::atomic<bool> sending{true};
  std::atomic<long> demo_frames_sent{0};
  std::thread hostile([&] {
    uvd::client::Client sender({kUrl, prefix});
    for (int d = 0; d < demos; ++d)
      sender.begin_demo("big" + std::to_string(d), "big" + std::to_string(d));
    std::vector<float> values(static_cast<std::size_t>(dim));
    cv::RNG rng(3);
    const auto start = Clock::now();
    for (int frame = 0; sending; ++frame) {
      const auto due = start + std::chrono::duration<double>(frame / rate);
      while (Clock::now() < due && sending) sender.handle(1);
      for (int d = 0; d < demos && sending; ++d) {
        for (std::size_t j = 0; j < values.size(); j += 64)
          values[j] = static_cast<float>(rng.uniform(-1.0, 1.0));
        sender.send_embedding("big" + std::to_string(d), "big" + std::to_string(d), frame,
                              uvd::client::Role::kDemo, "wide-test-encoder", values);
        ++demo_frames_sent;
      }
    }
  });
  std::atomic<bool> sampling{true};
  std::atomic<double> peak_rss{uvd::e2e::rss_mib(daemon.pid())};
  const double rss_start = peak_rss;
  std::thread sampler([&] {
    while (sampling) {
      peak_rss = std::max(peak_rss.load(), uvd::e2e::rss_mib(daemon.pid()));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });

  const auto start = Clock::now();
  int good_sent = 0;
  for (; seconds_since(start) < seconds; ++good_sent) {
    const auto due = start + std::chrono::microseconds(33333) * good_sent;
    while (Clock::now() < due) good.handle(1);
    sent_at[good_sent] = Clock::now();
    good.send_frame("good", "g", good_sent, uvd::client::Role::kLive,
                    scene(good_sent % (3 * kStage)));
  }
  sending = false;
  hostile.join();
  for (const auto until = Clock::now() + std::chrono::seconds(3); Clock::now() < until;)
    good.handle(50);
  sampling = false;
  sampler.join();
  int status = 0;
  const bool running = ::waitpid(daemon.pid(), &status, WNOHANG) == 0;
  std::string state = "running";
  if (!running)
    state = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                : "exited with " + std::to_string(WEXITSTATUS(status));
  // From the start of the flood to its end (a daemon that died sends no more).
  heartbeats.insert(heartbeats.begin(), start);
  heartbeats.push_back(Clock::now());
  double heartbeat_gap_s = 0;
  for (std::size_t k = 1; k < heartbeats.size(); ++k)
    heartbeat_gap_s = std::max(
        heartbeat_gap_s, std::chrono::duration<double>(heartbeats[k] - heartbeats[k - 1]).count());
  std::string error_text;
  for (const auto& [code, n] : errors) error_text += " " + code + "=" + std::to_string(n);
  std::printf(
      "%s: %d demos x %.0f/s of %d-d for %.0f s (%ld frames, %.0f MB sent): RSS %.0f -> peak "
      "%.0f MiB; good stream %zu of %d goals, latency p50 %.0f ms p99 %.0f ms (send to receipt "
      "p50 %.0f ms p99 %.0f ms; uvdd received %lld, dropped %lld); heartbeat longest gap %.1f s; "
      "daemon %s; errors:%s\n",
      label.c_str(), demos, rate, dim, seconds, demo_frames_sent.load(),
      static_cast<double>(demo_frames_sent.load()) * dim * 4 / 1e6, rss_start, peak_rss.load(),
      latency_ms.size(), good_sent, percentile(latency_ms, 50), percentile(latency_ms, 99),
      percentile(round_trip_ms, 50), percentile(round_trip_ms, 99),
      static_cast<long long>(good_status.received), static_cast<long long>(good_status.dropped),
      heartbeat_gap_s, state.c_str(), error_text.empty() ? " none" : error_text.c_str());
  std::fflush(stdout);
  if (running) {
    daemon.signal(SIGTERM);
    daemon.wait();
  }
  fs::remove_all(dir);
  return 0;
}
