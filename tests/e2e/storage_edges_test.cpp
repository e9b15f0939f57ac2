/// @file uvdd's task storage at its edges, over real LCM inside the private network namespace:
/// a full disk and a read-only data directory. Each uvdd runs in its own mount namespace
/// (`unshare -m`, private propagation) where the test mounts a small tmpfs or a read-only bind
/// mount over the data directory; the mounts vanish with the daemon and never reach the host.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "proto_lcm/lcm_url.h"
#include "tests/e2e/process.h"
#include "tests/fixtures/test_media.h"

namespace uvd::e2e {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kUrl = proto::kBuiltinLcmUrl;
constexpr int kStage = 40;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, kStage, 160, 120); }

class StorageEdges : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(std::getenv("UVD_IN_NETNS") != nullptr, true)
        << "run inside tests/e2e/netns_run.sh (LCM traffic must stay in a private namespace)";
    dir_ = fs::temp_directory_path() /
           ("uvd_storage_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    data_ = dir_ / "data";
    fs::create_directories(data_);
    prefix_ = std::string("STORE") + std::to_string(++counter_) + "_";
  }
  void TearDown() override {
    daemon_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Starts uvdd in a new mount namespace after running `mounts` there (shell commands); true
  // once it answers a task list request. On failure the test has failed with uvdd's log.
  bool start_daemon(const std::vector<std::string>& mounts) {
    std::string script = "set -e; ";
    for (const std::string& m : mounts) script += m + "; ";
    script += "exec \"$0\" \"$@\"";
    daemon_ = std::make_unique<Process>(
        std::vector<std::string>{"/usr/bin/unshare", "-m", "--propagation", "private", "--",
                                 "/bin/sh", "-c", script, UVDD_BIN, "--lcm-url", kUrl, "--prefix",
                                 prefix_, "--data-dir", data_.string(), "--log-level", "info",
                                 "--live-queue", "64"},
        (dir_ / "uvdd.log").string());
    client::Client probe({kUrl, prefix_});
    for (int i = 0; i < 50 && !exited(); ++i) {
      probe.request_tasks();
      try {
        probe.wait_tasks(std::chrono::milliseconds(200));
        return true;
      } catch (const client::ClientError&) {
      }
    }
    const bool gone = exited();
    const int code = gone ? daemon_->wait() : -1;
    ADD_FAILURE() << "uvdd did not come up"
                  << (gone ? " (exited " + std::to_string(code) + ")" : "") << "; its log:\n"
                  << log();
    return false;
  }

  // True once the daemon process has exited (a zombie until waited for).
  bool exited() const {
    std::ifstream stat("/proc/" + std::to_string(daemon_->pid()) + "/stat");
    std::string pid, name, state;
    stat >> pid >> name >> state;
    return !stat || state == "Z";
  }

  std::string log() const {
    std::ifstream in(dir_ / "uvdd.log");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  // `path` as the daemon sees it, through its mount namespace.
  fs::path seen_by_daemon(const fs::path& path) const {
    return fs::path("/proc/" + std::to_string(daemon_->pid()) + "/root") / path.relative_path();
  }

  // Writes frames 0..n-1 of the scene as PNG files; returns the folder.
  std::string write_frames(int n) const {
    const fs::path folder = dir_ / "frames";
    fs::create_directories(folder);
    for (int i = 0; i < n; ++i) {
      cv::Mat bgr;
      cv::cvtColor(scene(i), bgr, cv::COLOR_RGB2BGR);
      char file[32];
      std::snprintf(file, sizeof file, "frame%04d.png", i);
      cv::imwrite((folder / file).string(), bgr);
    }
    return folder.string();
  }

  // The files of the task directory as the daemon sees them: "name (bytes)" each, sorted.
  std::vector<std::string> task_files() const {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(seen_by_daemon(data_ / "tasks")))
      files.push_back(e.path().filename().string() + " (" + std::to_string(e.file_size()) + ")");
    std::sort(files.begin(), files.end());
    return files;
  }

  // Sends frames 0..n-1 of the scene at 60 Hz (the demo queue never fills).
  static void send_frames(client::Client& c, const std::string& stream, const std::string& episode,
                          int n, client::Role role) {
    const auto start = Clock::now();
    for (int i = 0; i < n; ++i) {
      const auto due = start + std::chrono::microseconds(16667) * i;
      while (Clock::now() < due) c.handle(1);
      c.send_frame(stream, episode, i, role, scene(i % (3 * kStage)));
    }
  }

  static uvd::subgoals_t record_demo(client::Client& c, const std::string& stream,
                                     const std::string& episode, int n) {
    c.begin_demo(stream, episode);
    send_frames(c, stream, episode, n, client::Role::kDemo);
    c.end_demo(stream, episode, n);
    return c.wait_final_subgoals(stream, episode);
  }

  static std::vector<std::string> task_ids(client::Client& c) {
    c.request_tasks();
    std::vector<std::string> ids;
    for (const auto& t : c.wait_tasks().tasks) ids.push_back(t.id);
    return ids;
  }

  // The first error with this code whose text mentions `mention`, waiting up to 3 s for it.
  static std::optional<uvd::error_t> await_error(client::Client& c,
                                                 const std::vector<uvd::error_t>& errors,
                                                 const std::string& code,
                                                 const std::string& mention) {
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    for (;;) {
      for (const auto& e : errors)
        if (e.code == code && e.text.find(mention) != std::string::npos) return e;
      if (Clock::now() >= deadline) return std::nullopt;
      c.handle(50);
    }
  }

  static std::string describe(const std::vector<uvd::error_t>& errors) {
    std::string out;
    for (const auto& e : errors) out += "\n  " + e.code + " '" + e.episode + "': " + e.text;
    return out.empty() ? " none" : out;
  }

  fs::path dir_;
  fs::path data_;
  std::string prefix_;
  std::unique_ptr<Process> daemon_;
  static inline int counter_ = 0;
};

// A demo whose task file does not fit on the disk gets storage_failed, and its partial file is
// removed at once: the space is free again and the next (smaller) demo is stored.
TEST_F(StorageEdges, FullDiskRemovesThePartialFileAndTheNextDemoFits) {
  // 1 MiB: a 120-frame task (pixel encoder, 12 KiB per frame) does not fit, a 40-frame one does.
  ASSERT_TRUE(start_daemon({"mount -t tmpfs -o size=1m uvd-full '" + data_.string() + "'"}));
  client::Client client({kUrl, prefix_});
  std::vector<uvd::error_t> errors;
  client.on_error([&](const uvd::error_t& e) { errors.push_back(e); });

  const uvd::subgoals_t big = record_demo(client, "cam0", "big", 3 * kStage);
  EXPECT_FALSE(big.stored);
  EXPECT_TRUE(await_error(client, errors, "storage_failed", "No space left on device"))
      << "errors:" << describe(errors);
  EXPECT_EQ(task_files(), std::vector<std::string>{}) << "the failed write left files behind";

  const uvd::subgoals_t small = record_demo(client, "cam0", "small", kStage);
  EXPECT_TRUE(small.stored) << "errors:" << describe(errors);
  const std::vector<std::string> files = task_files();
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].rfind("small.task (", 0), 0u) << files[0];
  EXPECT_EQ(task_ids(client), std::vector<std::string>{"small"});
}

// A read-only data directory holding a leftover temporary file: uvdd starts, says it cannot
// persist, and serves the stored tasks; storing or deleting gets storage_failed naming the
// directory and "read-only".
TEST_F(StorageEdges, ReadOnlyDataDirWithALeftoverTemporaryServesStoredTasks) {
  const fs::path tasks = data_ / "tasks";
  ASSERT_TRUE(start_daemon({}));
  {
    client::Client client({kUrl, prefix_});
    ASSERT_TRUE(record_demo(client, "cam0", "kept", 3 * kStage).stored);
  }
  daemon_->signal(SIGTERM);
  ASSERT_EQ(daemon_->wait(), 0);
  std::ofstream(tasks / ".kept.3.tmp") << "half written";  // as a crash mid-write leaves it

  const std::string d = "'" + data_.string() + "'";
  ASSERT_TRUE(start_daemon({"mount --bind " + d + " " + d, "mount -o remount,bind,ro " + d}));
  // The data directory really is read-only for the daemon.
  {
    std::ifstream mountinfo("/proc/" + std::to_string(daemon_->pid()) + "/mountinfo");
    bool read_only = false;
    for (std::string line; std::getline(mountinfo, line);) {
      std::istringstream fields(line);
      std::string id, parent, device, root, point, options;
      fields >> id >> parent >> device >> root >> point >> options;
      read_only |= point == data_.string() && options.rfind("ro", 0) == 0;
    }
    ASSERT_TRUE(read_only) << data_ << " is not mounted read-only for uvdd";
  }
  const std::string start_log = log();
  EXPECT_NE(start_log.find(tasks.string() + " is read-only"), std::string::npos) << start_log;

  client::Client client({kUrl, prefix_});
  std::vector<uvd::error_t> errors;
  client.on_error([&](const uvd::error_t& e) { errors.push_back(e); });
  EXPECT_EQ(task_ids(client), std::vector<std::string>{"kept"});       // LIST_TASKS
  const uvd::subgoals_t fetched = client.fetch_task_subgoals("kept");  // GET_TASK
  EXPECT_TRUE(fetched.stored);
  EXPECT_GE(fetched.num_subgoals, 2);

  // SET_TASK and a live run through the whole task.
  client.follow_task("arm", "kept");
  std::vector<uvd::goal_t> goals;
  client.on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "arm") goals.push_back(g);
  });
  const int frames = 3 * kStage;
  send_frames(client, "arm", "run", frames, client::Role::kLive);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (goals.size() < static_cast<std::size_t>(frames) && Clock::now() < deadline)
    client.handle(50);
  ASSERT_EQ(goals.size(), static_cast<std::size_t>(frames)) << "errors:" << describe(errors);
  EXPECT_EQ(goals.back().task_id, "kept");
  EXPECT_TRUE(goals.back().done);

  // A new demo is decomposed and announced, but not stored, and the sender is told why.
  const uvd::subgoals_t fresh = record_demo(client, "cam1", "fresh", kStage);
  EXPECT_FALSE(fresh.stored);
  const auto not_stored = await_error(client, errors, "storage_failed", "task 'fresh'");
  ASSERT_TRUE(not_stored) << "errors:" << describe(errors);
  EXPECT_NE(not_stored->text.find(tasks.string() + ": read-only"), std::string::npos)
      << not_stored->text;

  // So is `uvd stream --demo --wait`, which says why.
  const auto [rc, out] = run(std::string(UVD_BIN) + " stream --frames " + write_frames(kStage) +
                             " --stream cam2 --demo fresh2 --encoding png --fps 60 --wait" +
                             " --lcm-url '" + kUrl + "' --prefix " + prefix_ + " 2>&1");
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("could not store the task: task 'fresh2' not stored: " + tasks.string() +
                     ": read-only"),
            std::string::npos)
      << out;

  // DELETE_TASK is refused the same way; the task stays, in memory and on disk.
  client.delete_task("kept");
  const auto not_deleted = await_error(client, errors, "storage_failed", "'kept'");
  ASSERT_TRUE(not_deleted) << "errors:" << describe(errors);
  EXPECT_NE(not_deleted->text.find(tasks.string() + ": read-only"), std::string::npos)
      << not_deleted->text;
  EXPECT_EQ(task_ids(client), std::vector<std::string>{"kept"});
  EXPECT_TRUE(fs::exists(tasks / "kept.task"));
  EXPECT_TRUE(fs::exists(tasks / ".kept.3.tmp"));  // cannot be removed, and is never loaded
}

}  // namespace
}  // namespace uvd::e2e
