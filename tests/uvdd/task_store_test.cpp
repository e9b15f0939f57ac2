/// @file The task library: atomic files, reload, id validation, corrupt files.

#include "daemon/uvdd/task_store.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "proto_lcm/task_file.h"

namespace uvd::uvdd {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("uvd_task_store_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

uvd::task_t make_task(const std::string& id, int frames = 40, int dim = 3) {
  uvd::task_t t{};
  t.created_utime = 1700000000000000;
  t.id = id;
  t.encoder = "0123456789abcdef";
  t.min_interval = 18;
  t.gamma = 0.08;
  t.num_frames = frames;
  t.dim = dim;
  for (int i = 0; i < frames; ++i) {
    t.embeddings.push_back(std::vector<float>(dim, static_cast<float>(i)));
    t.frame_indices.push_back(i);
    t.labels.push_back(i <= 19 ? 0 : 1);
  }
  t.num_subgoals = 2;
  t.subgoals = {19, frames - 1};
  t.budgets = {20, frames - 20};
  t.thumbnails.assign(2, uvd::image_data_t{});
  return t;
}

TEST(TaskStore, PutSurvivesReopeningAndRemoveDeletesTheFile) {
  TempDir dir;
  {
    TaskStore store(dir.path);
    EXPECT_EQ(store.size(), 0);
    const auto task = store.put(make_task("demo-1"));
    EXPECT_EQ(task->subgoals.rows(), 2);
    EXPECT_FLOAT_EQ(task->subgoals(0, 0), 19.0f);
    EXPECT_TRUE(fs::exists(dir.path / "tasks" / "demo-1.task"));
    store.put(make_task("demo-2"));
  }
  TaskStore reopened(dir.path);
  ASSERT_EQ(reopened.size(), 2);
  const auto task = reopened.get("demo-1");
  ASSERT_NE(task, nullptr);
  EXPECT_EQ(task->record.subgoals, (std::vector<int>{19, 39}));
  EXPECT_EQ(task->frames.rows(), 40);
  EXPECT_EQ(reopened.list().front().id, "demo-1");
  EXPECT_TRUE(reopened.remove("demo-1"));
  EXPECT_FALSE(reopened.remove("demo-1"));
  EXPECT_FALSE(fs::exists(dir.path / "tasks" / "demo-1.task"));
  EXPECT_EQ(TaskStore(dir.path).size(), 1);
}

TEST(TaskStore, InvalidRecordsAreRefusedNamingTheField) {
  TempDir dir;
  TaskStore store(dir.path);
  auto bad_id = make_task("../x");
  EXPECT_THROW(store.put(bad_id), std::invalid_argument);
  auto bad_subgoal = make_task("ok");
  bad_subgoal.subgoals[1] = 40;
  try {
    store.put(bad_subgoal);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("subgoals[1]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.size(), 0);
  EXPECT_TRUE(fs::is_empty(dir.path / "tasks"));
}

TEST(TaskStore, CorruptFilesAreSkippedAndLeftoverTemporariesRemoved) {
  TempDir dir;
  { TaskStore(dir.path).put(make_task("good")); }
  const fs::path tasks = dir.path / "tasks";
  std::ofstream(tasks / "junk.task") << "not an lcm message";
  // A truncated copy of a real task file.
  {
    std::ifstream in(tasks / "good.task", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(tasks / "cut.task", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  // A file whose content is another task.
  fs::copy_file(tasks / "good.task", tasks / "other.task");
  // A temporary left by a crash two minutes ago, and one of a write in progress of another
  // daemon sharing the directory.
  std::ofstream(tasks / ".good.7.tmp") << "half written";
  fs::last_write_time(tasks / ".good.7.tmp",
                      fs::file_time_type::clock::now() - std::chrono::minutes(2));
  std::ofstream(tasks / ".new.otherhost-12-1.tmp") << "being written";
  TaskStore store(dir.path);
  EXPECT_EQ(store.size(), 1);
  EXPECT_TRUE(store.contains("good"));
  EXPECT_FALSE(fs::exists(tasks / ".good.7.tmp"));
  EXPECT_TRUE(fs::exists(tasks / ".new.otherhost-12-1.tmp"));
  EXPECT_THROW(TaskStore::read_file(tasks / "cut.task"), StorageError);
}

// Writes `record` as a task file without any check (as a corrupt disk or another program
// would).
void write_unchecked(const fs::path& file, const uvd::task_t& record) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(record.getEncodedSize()));
  record.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// A task file with byte 0xFF (or a control character) in its encoder is refused by name, and
// the rest of the library is served: before, it was loaded and published, and every reader of
// the task list failed on it (uvd tasks list --json: JSON error 316).
TEST(TaskStore, AFileWithAnUnprintableEncoderIsRefusedAndTheOthersServed) {
  TempDir dir;
  { TaskStore(dir.path).put(make_task("good")); }
  const fs::path tasks = dir.path / "tasks";
  uvd::task_t bad = make_task("bad");
  bad.encoder =
      "pix\xff"
      "el";
  write_unchecked(tasks / "bad.task", bad);
  uvd::task_t escape = make_task("escape");
  escape.encoder = "x\x1b[2J\nfake";
  write_unchecked(tasks / "escape.task", escape);
  try {
    TaskStore::read_file(tasks / "bad.task");
    ADD_FAILURE() << "bad.task was read";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.task: encoder: byte 3 (0xff) is not valid UTF-8"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(TaskStore::read_file(tasks / "escape.task"), StorageError);
  TaskStore store(dir.path);
  EXPECT_EQ(store.size(), 1);
  EXPECT_TRUE(store.contains("good"));
  EXPECT_FALSE(store.contains("bad"));
  EXPECT_FALSE(store.contains("escape"));
  ASSERT_EQ(store.list().size(), 1u);
  EXPECT_EQ(store.list()[0].id, "good");
}

// Two stores on one directory, as two daemons sharing a data directory: each sees the tasks the
// other stores (at once through get(), in list() after refresh()), rewrites and deletions too.
TEST(TaskStore, StoresSharingADirectorySeeEachOthersTasks) {
  TempDir dir;
  TaskStore a(dir.path);
  TaskStore b(dir.path);
  EXPECT_FALSE(b.refresh());  // nothing changed since it opened
  a.put(make_task("first", 40));
  ASSERT_NE(b.get("first"), nullptr);  // read from its file on a miss
  EXPECT_EQ(b.get("first")->record.num_frames, 40);
  a.put(make_task("second", 30));
  EXPECT_EQ(b.size(), 1);
  EXPECT_TRUE(b.refresh());
  EXPECT_EQ(b.size(), 2);
  EXPECT_FALSE(b.refresh());  // the same listing again: no change

  // Deleted and recorded again under the same id (a new file: put() never overwrites).
  EXPECT_TRUE(b.remove("second"));
  a.put(make_task("second", 50));
  EXPECT_TRUE(b.refresh());
  EXPECT_EQ(b.get("second")->record.num_frames, 50);
  EXPECT_TRUE(a.remove("first"));
  EXPECT_TRUE(b.refresh());
  EXPECT_EQ(b.get("first"), nullptr);
  ASSERT_EQ(b.list().size(), 1u);
  EXPECT_EQ(b.list()[0].id, "second");
  // What b stores, a sees; a's own tasks are not read again.
  b.put(make_task("third", 25));
  EXPECT_TRUE(a.refresh());
  EXPECT_EQ(a.size(), 2);
  EXPECT_FALSE(a.refresh());
}

// Two daemons sharing a data directory store a demo of the same id at once: the second put()
// is refused (TaskExistsError) and the first task stays, on disk and in both stores. Before,
// the second silently replaced the first, and both senders were told it was stored.
TEST(TaskStore, AnExistingTaskIsNeverOverwrittenByAnotherStore) {
  TempDir dir;
  TaskStore a(dir.path);
  TaskStore b(dir.path);
  a.put(make_task("same", 40));
  try {
    b.put(make_task("same", 60));
    ADD_FAILURE() << "the second store overwrote the task";
  } catch (const TaskExistsError& e) {
    EXPECT_NE(std::string(e.what()).find("task 'same' exists already"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(TaskStore::read_file(dir.path / "tasks" / "same.task").num_frames, 40);
  EXPECT_EQ(a.get("same")->record.num_frames, 40);
  EXPECT_EQ(b.get("same")->record.num_frames, 40);
  // Also within one store, and nothing is left behind.
  EXPECT_THROW(a.put(make_task("same", 50)), TaskExistsError);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path / "tasks")) {
    EXPECT_EQ(entry.path().filename(), "same.task");
    ++files;
  }
  EXPECT_EQ(files, 1);
}

// The summary of a task file is read from its header and subgoal rows only, and agrees with
// the whole file; a file cut short is refused naming the field that runs past its end.
TEST(TaskStore, ATaskFilesSummaryIsReadWithoutItsEmbeddings) {
  TempDir dir;
  TaskStore(dir.path).put(make_task("whole", 300, 64));
  const fs::path file = dir.path / "tasks" / "whole.task";
  const uvd::task_info_t summary = proto::read_task_summary(file.string());
  const uvd::task_info_t expected = task_info(TaskStore::read_file(file));
  EXPECT_EQ(summary.id, expected.id);
  EXPECT_EQ(summary.encoder, expected.encoder);
  EXPECT_EQ(summary.created_utime, expected.created_utime);
  EXPECT_EQ(summary.num_frames, 300);
  EXPECT_EQ(summary.dim, 64);
  EXPECT_EQ(summary.subgoals, expected.subgoals);
  EXPECT_EQ(summary.budgets, expected.budgets);
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir.path / "cut.task", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    proto::read_task_summary((dir.path / "cut.task").string());
    ADD_FAILURE() << "a file cut in half was summarized";
  } catch (const proto::TaskFileError& e) {
    EXPECT_NE(std::string(e.what()).find("embeddings"), std::string::npos) << e.what();
  }
}

// Issue 23, finding 9: every task was loaded at start and kept, at 2.4-5x its file's size.
// Tasks are now loaded when first needed (get()), hold their embeddings once (about the file's
// size), and beyond max-task-memory the least recently used one nobody holds is unloaded; one a
// stream follows (held) stays, and an unloaded one is read again when next needed.
TEST(TaskStore, TasksAreLoadedWhenNeededAndTheLeastRecentlyUsedUnloadedBeyondTheBudget) {
  TempDir dir;
  constexpr int kFrames = 64;
  constexpr int kDim = 1024;  // 256 KiB of embeddings a task
  {
    TaskStore writer(dir.path);
    for (int k = 0; k < 3; ++k) writer.put(make_task("t" + std::to_string(k), kFrames, kDim));
  }
  const std::uintmax_t file_bytes = fs::file_size(dir.path / "tasks" / "t0.task");
  const std::size_t budget = 600 << 10;  // two tasks fit, not three
  TaskStore store(dir.path, budget);
  EXPECT_EQ(store.size(), 3);
  EXPECT_EQ(store.loaded_count(), 0);  // summaries only
  ASSERT_EQ(store.list().size(), 3u);
  EXPECT_EQ(store.list()[2].num_frames, kFrames);

  std::shared_ptr<const StoredTask> followed = store.get("t0");  // as a stream holds it
  ASSERT_NE(followed, nullptr);
  EXPECT_TRUE(followed->record.embeddings.empty());  // held once, in the matrix
  const std::size_t bytes = followed->memory_bytes();
  EXPECT_GT(static_cast<double>(bytes), 0.9 * static_cast<double>(file_bytes));
  EXPECT_LT(static_cast<double>(bytes), 1.1 * static_cast<double>(file_bytes));
  ASSERT_NE(store.get("t1"), nullptr);
  EXPECT_EQ(store.loaded_count(), 2);
  ASSERT_NE(store.get("t2"), nullptr);  // over the budget: t1 goes, t0 is held
  EXPECT_EQ(store.loaded_count(), 2);
  EXPECT_LE(store.loaded_bytes(), budget);
  EXPECT_EQ(store.get("t0"), followed);  // the same copy, never unloaded while held

  followed.reset();  // the stream follows another task now
  // Read again; t2, the least recently used now, goes.
  const std::shared_ptr<const StoredTask> again = store.get("t1");
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(again->frames(5, 0), 5.0F);
  EXPECT_EQ(again->frames.rows(), kFrames);
  EXPECT_EQ(store.loaded_count(), 2);
  EXPECT_LE(store.loaded_bytes(), budget);
  EXPECT_EQ(store.size(), 3);  // unloaded, not forgotten
  EXPECT_TRUE(store.contains("t0"));
}

std::vector<std::string> files_in(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A write that fails half way (here: the file-size limit, EFBIG, as a full disk gives ENOSPC)
// removes its temporary file at once, and the next write that fits succeeds.
TEST(TaskStore, AFailedWriteRemovesItsTemporaryFile) {
  TempDir dir;
  TaskStore store(dir.path);
  store.put(make_task("before"));
  const uvd::task_t large = make_task("large", 4000, 64);  // about 1 MB
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // write() fails instead of a signal
  rlimit limited = saved;
  limited.rlim_cur = 256 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  std::string failure;
  try {
    store.put(large);
  } catch (const StorageError& e) {
    failure = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(failure.find("write failed: File too large"), std::string::npos) << failure;
  EXPECT_EQ(files_in(dir.path / "tasks"), std::vector<std::string>{"before.task"});
  EXPECT_FALSE(store.contains("large"));
  store.put(large);
  EXPECT_EQ(files_in(dir.path / "tasks"), (std::vector<std::string>{"before.task", "large.task"}));
}

// Runs `body` in a child process with a mount namespace of its own (private propagation, so
// nothing it mounts reaches the host) where `directory` is bind-mounted read-only (root ignores
// file modes); returns what `body` returned, or why it could not run.
std::string with_read_only(const fs::path& directory, const std::function<std::string()>& body) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    ::close(pipe_fds[0]);
    const char* d = directory.c_str();
    std::string out;
    if (::unshare(CLONE_NEWNS) != 0) {
      out = std::string("unshare(CLONE_NEWNS): ") + std::strerror(errno);
    } else if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
      out = std::string("making / private: ") + std::strerror(errno);
    } else if (::mount(d, d, nullptr, MS_BIND, nullptr) != 0 ||
               ::mount(nullptr, d, nullptr, MS_REMOUNT | MS_BIND | MS_RDONLY, nullptr) != 0) {
      out = std::string("read-only bind mount: ") + std::strerror(errno);
    } else {
      try {
        out = body();
      } catch (const std::exception& e) {
        out = std::string("exception: ") + e.what();
      }
    }
    const ssize_t written = ::write(pipe_fds[1], out.data(), out.size());
    ::_exit(written == static_cast<ssize_t>(out.size()) ? 0 : 1);
  }
  ::close(pipe_fds[1]);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) out.append(buffer, n);
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return out;
}

// What a put says: "stored" or the error.
std::string try_put(TaskStore& store, const std::string& id) {
  try {
    store.put(make_task(id));
    return "stored";
  } catch (const StorageError& e) {
    return e.what();
  }
}

// A read-only data directory holding a leftover temporary file: the store opens, serves its
// tasks and refuses to write, naming the directory and "read-only".
TEST(TaskStore, AReadOnlyDirectoryIsServedReadOnly) {
  TempDir dir;
  { TaskStore(dir.path).put(make_task("good")); }
  const fs::path tasks = dir.path / "tasks";
  std::ofstream(tasks / ".good.7.tmp") << "half written";
  const std::string report = with_read_only(dir.path, [&] {
    TaskStore store(dir.path);
    std::string out = "loaded " + std::to_string(store.size());
    out += "\nput: " + try_put(store, "new");
    try {
      out += store.remove("good") ? "\nremove: removed" : "\nremove: not found";
    } catch (const StorageError& e) {
      out += std::string("\nremove: ") + e.what();
    }
    return out + "\nstill " + std::to_string(store.size()) + " " + store.get("good")->record.id;
  });
  const std::string where = tasks.string() + ": read-only (Read-only file system): ";
  EXPECT_EQ(report, "loaded 1\nput: " + where + "new tasks cannot be stored\nremove: " + where +
                        "task 'good' cannot be deleted\nstill 1 good");
  EXPECT_EQ(files_in(tasks), (std::vector<std::string>{".good.7.tmp", "good.task"}));
}

// A read-only data directory without a tasks directory opens with no tasks; once it is
// writable again (remounted), the next put creates the directory and stores.
TEST(TaskStore, AnEmptyReadOnlyDataDirectoryOpensAndStoresOnceWritable) {
  TempDir dir;
  fs::create_directories(dir.path);
  const std::string report = with_read_only(dir.path, [&] {
    TaskStore store(dir.path);
    std::string out = "loaded " + std::to_string(store.size());
    out += "\nput: " + try_put(store, "a");
    const char* d = dir.path.c_str();
    if (::mount(nullptr, d, nullptr, MS_REMOUNT | MS_BIND, nullptr) != 0)
      return out + "\nremount read-write: " + std::strerror(errno);
    out += "\nput: " + try_put(store, "a");
    return out + "\nhas " + std::to_string(store.size());
  });
  EXPECT_EQ(report, "loaded 0\nput: " + (dir.path / "tasks").string() +
                        ": read-only (Read-only file system): new tasks cannot be stored\nput: "
                        "stored\nhas 1");
  EXPECT_EQ(files_in(dir.path / "tasks"), std::vector<std::string>{"a.task"});
}

std::vector<char> read_all(int fd) {
  std::vector<char> bytes;
  char buffer[1 << 16];
  ssize_t n;
  while ((n = ::pread(fd, buffer, sizeof buffer, static_cast<off_t>(bytes.size()))) > 0)
    bytes.insert(bytes.end(), buffer, buffer + n);
  return bytes;
}

// Atomic means whoever reads the task file finds one version of the task, whole, or no file
// (a task is never overwritten: it is deleted and stored again), never a mix or a truncated file.
TEST(TaskStore, StoringATaskIsAtomic) {
  TempDir dir;
  TaskStore store(dir.path);
  store.put(make_task("t", 40));
  const fs::path file = dir.path / "tasks" / "t.task";

  // A reader that opened the file before it was deleted and stored again still reads the old
  // task, whole: the new version arrives under the name in one step, never over the old bytes.
  const int before = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(before, 0);
  ASSERT_TRUE(store.remove("t"));
  store.put(make_task("t", 60));
  const std::vector<char> old_bytes = read_all(before);
  ::close(before);
  uvd::task_t old_task{};
  ASSERT_EQ(old_task.decode(old_bytes.data(), 0, static_cast<int>(old_bytes.size())),
            static_cast<int>(old_bytes.size()));
  EXPECT_EQ(old_task.num_frames, 40);
  EXPECT_EQ(TaskStore(dir.path).get("t")->record.num_frames, 60);

  // A reader racing many stores of a large task (megabytes, so a write takes a while) always
  // finds one of the versions, whole, or none.
  const uvd::task_t small = make_task("t", 8000, 64);
  const uvd::task_t large = make_task("t", 9000, 64);
  std::atomic<bool> writing{true};
  std::atomic<int> reads{0};
  int whole = 0;
  int broken = 0;
  std::string first_problem;
  std::thread reader([&] {
    while (writing) {
      if (!fs::exists(file)) continue;
      try {
        const int frames = TaskStore::read_file(file).num_frames;
        if (frames == 8000 || frames == 9000 || frames == 60) {
          ++whole;
        } else {
          ++broken;
          if (first_problem.empty()) first_problem = "num_frames " + std::to_string(frames);
        }
      } catch (const StorageError& e) {
        // Deleted between the check and the open: no file is allowed, a broken one is not.
        if (std::string(e.what()).find("cannot open") != std::string::npos) continue;
        if (broken++ == 0) first_problem = e.what();
      }
      ++reads;
    }
  });
  // At least twelve stores, and on until the reader has read twelve times (however the two
  // threads get scheduled); the last one writes the large version.
  int puts = 0;
  while (puts < 12 || reads < 12 || puts % 2 != 0) {
    store.remove("t");
    store.put(puts++ % 2 == 0 ? small : large);
  }
  writing = false;
  reader.join();
  EXPECT_EQ(broken, 0) << "first: " << first_problem;
  EXPECT_GT(whole, 0);

  EXPECT_EQ(TaskStore(dir.path).get("t")->record.num_frames, 9000);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path / "tasks")) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace uvd::uvdd
