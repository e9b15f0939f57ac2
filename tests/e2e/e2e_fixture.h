#pragma once
/// @file The fixture of the end-to-end tests: a real uvdd process on real LCM inside the
/// private network namespace (tests/e2e/netns_run.sh, ttl=0), its own prefix and folder per
/// test, and helpers to drive the uvd CLI.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "proto_lcm/lcm_url.h"
#include "tests/e2e/process.h"
#include "tests/fixtures/test_media.h"

namespace uvd::e2e {

namespace fs = std::filesystem;

constexpr const char* kUrl = proto::kBuiltinLcmUrl;
constexpr int kStage = 40;

inline cv::Mat scene(int t) { return encode::testing::scene_frame(t, kStage, 160, 120); }

class E2e : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(std::getenv("UVD_IN_NETNS") != nullptr, true)
        << "run inside tests/e2e/netns_run.sh (LCM traffic must stay in a private namespace)";
    // A parameterized test's name has a '/' ("Name/0"): one folder all the same.
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("uvd_e2e_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Every test gets its own prefix, so nothing leaks between tests.
    prefix_ = std::string("E2E") + std::to_string(++counter_) + "_";
  }
  void TearDown() override {
    daemon_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // These tests check what uvdd answers, not how much load it takes (bench_streams does): a
  // deep live queue and no live-frame deadline keep a stall of this shared machine from
  // dropping a stale frame, unless `extra` sets --live-queue or --live-frame-deadline-ms itself.
  void start_daemon(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {UVDD_BIN,
                                     "--lcm-url",
                                     daemon_url_,
                                     "--prefix",
                                     prefix_,
                                     "--data-dir",
                                     (dir_ / "data").string(),
                                     "--log-level",
                                     "info"};
    if (std::find(extra.begin(), extra.end(), "--live-queue") == extra.end())
      extra.insert(extra.end(), {"--live-queue", "64"});
    if (std::find(extra.begin(), extra.end(), "--live-frame-deadline-ms") == extra.end())
      extra.insert(extra.end(), {"--live-frame-deadline-ms", "0"});
    argv.insert(argv.end(), extra.begin(), extra.end());
    daemon_ = std::make_unique<Process>(argv, (dir_ / "uvdd.log").string());
    // Ready once it answers a task list request.
    client::Client probe({daemon_url_, prefix_});
    for (int i = 0; i < 50; ++i) {
      probe.request_tasks();
      try {
        probe.wait_tasks(std::chrono::milliseconds(200));
        return;
      } catch (const client::ClientError&) {
      }
    }
    FAIL() << "uvdd did not come up; log in " << dir_ / "uvdd.log";
  }

  // Writes frames ts of the scene as PNG files; returns the folder.
  std::string write_frames(const std::string& name, const std::vector<int>& ts) {
    const fs::path folder = dir_ / name;
    fs::create_directories(folder);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      cv::Mat bgr;
      cv::cvtColor(scene(ts[i]), bgr, cv::COLOR_RGB2BGR);
      char file[32];
      std::snprintf(file, sizeof file, "frame%04zu.png", i);
      cv::imwrite((folder / file).string(), bgr);
    }
    return folder.string();
  }

  std::string cli(const std::string& args) const {
    return std::string(UVD_BIN) + " " + args + " --lcm-url '" + kUrl + "' --prefix " + prefix_;
  }

  static std::vector<int> range(int n) {
    std::vector<int> v(n);
    for (int i = 0; i < n; ++i) v[i] = i;
    return v;
  }

  // uvdd options under which a demo of zigzag frames has a subgoal at almost every frame: no
  // smoothing, no minimal interval, no provisional lists, and no rate limit on its frames.
  static std::vector<std::string> many_subgoals_options() {
    return {"--min-interval",         "0", "--gamma",           "100",
            "--provisional-interval", "0", "--max-stream-rate", "100000"};
  }

  // Records demo `episode` of `frames` frames jumping to and fro in the scene (so that the
  // distance curve turns at almost every frame); returns its final list.
  static uvd::subgoals_t record_zigzag_demo(client::Client& client, const std::string& stream,
                                            const std::string& episode, int frames) {
    client.begin_demo(stream, episode);
    for (int t = 0; t < frames; ++t) {
      client.send_frame(stream, episode, t, client::Role::kDemo, scene((t * 37) % (3 * kStage)));
      client.handle(0);
    }
    return client.finish_demo(stream, episode, frames, std::chrono::seconds(60));
  }

  // Resident memory of the daemon, MiB (from /proc).
  double daemon_rss_mib() const { return rss_mib(daemon_->pid()); }

  fs::path dir_;
  std::string daemon_url_ = kUrl;  // where start_daemon() puts uvdd
  std::string prefix_;
  std::unique_ptr<Process> daemon_;
  static inline int counter_ = 0;
};

}  // namespace uvd::e2e
