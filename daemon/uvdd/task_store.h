#pragma once
/// @file The task library under --data-dir: one file per task, written atomically, reloaded
/// on start.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"
#include "uvd/task_info_t.hpp"
#include "uvd/task_list_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::uvdd {

/// A task file could not be written, read or removed; the message names the file and reason.
struct StorageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A task of that id is stored already (by this daemon or another sharing the directory); it
/// was left as it is.
struct TaskExistsError : StorageError {
  using StorageError::StorageError;
};

/// A stored task with its matrices ready for the core. Its embeddings are held once, in
/// `frames`: `record` keeps everything else of the file but not its embedding rows (empty).
struct StoredTask {
  uvd::task_t record;        ///< What is on disk, less `embeddings`.
  Embeddings frames;         ///< Embedding of every demo frame (num_frames x dim).
  Embeddings subgoals;       ///< Embeddings of the subgoal frames (num_subgoals x dim).
  std::vector<int> budgets;  ///< Budget of each subgoal.
  std::vector<int> labels;   ///< Subgoal index of every demo frame.
  /// Bytes it holds in memory (matrices, thumbnails and the per-frame arrays).
  std::size_t memory_bytes() const;
};

/// Builds the matrices of a validated record (proto::validate_task), moving its embedding rows
/// into them one by one (so that they are never held twice for long).
std::shared_ptr<const StoredTask> make_stored_task(uvd::task_t record);

/// The summary of a task published on the TASKS channel.
uvd::task_info_t task_info(const uvd::task_t& record);

class TaskStore;
/// The TASKS message: the summary of every task in `store`, stamped now.
uvd::task_list_t task_list(const TaskStore& store);

/// Tasks on disk, one `<id>.task` file each (the LCM encoding of uvd::task_t). Thread-safe.
/// Several daemons may share one data directory (on one host, or on several through a shared
/// file system): each sees the others' tasks through get() and refresh().
///
/// The store knows every task by its summary (read from the file's header and subgoal rows, a
/// few KB whatever the file's size) and loads a task's embeddings only when get() first needs
/// them. Loaded tasks are kept up to `max_loaded_bytes` in all: beyond it, the least recently
/// used ones that nobody holds (no stream follows them, no answer is being sent) are unloaded,
/// to be read again when next needed. A task somebody holds is never unloaded, so the budget
/// may be exceeded by the tasks in use.
class TaskStore {
 public:
  /// Loaded tasks kept by default: 1 GiB.
  static constexpr std::size_t kDefaultMaxLoadedBytes = std::size_t{1} << 30;

  /// Opens (creating if needed) `data_dir`/tasks, removes leftover temporary files (those
  /// older than a minute: a younger one may be another daemon's write in progress) and reads
  /// the summary of every task (not its embeddings); unreadable ones are logged and skipped. A
  /// directory that cannot be written (read-only file system, no permission) is served read-only:
  /// its tasks (none if a read-only data directory has no tasks directory) are loaded, its leftover
  /// temporaries left in place (they are never loaded), and a warning is logged. Throws
  /// StorageError if the directory cannot be created (other than read-only) or read.
  explicit TaskStore(const std::filesystem::path& data_dir,
                     std::size_t max_loaded_bytes = kDefaultMaxLoadedBytes);

  /// Writes a new task atomically (temporary file, fsync, a rename that never replaces, fsync
  /// of the directory) and makes it visible. An existing task is never overwritten, even one
  /// another daemon sharing the directory stored a moment before: that throws TaskExistsError
  /// and leaves it as it is. The rename is renameat2(RENAME_NOREPLACE); on a file system
  /// without it, link() then unlink(); without hard links either, a check then rename()
  /// (which two daemons storing one id at the same instant can race; each fallback is logged
  /// once). Throws std::invalid_argument for a bad record, StorageError on I/O (the temporary
  /// file is removed at once, so a full disk gets its space back) or if the directory is
  /// read-only (the message names the directory and says "read-only").
  std::shared_ptr<const StoredTask> put(uvd::task_t record);
  /// The task with this id, or null; read from its file if it is not loaded (one stored by
  /// another process since the last refresh() too, and one unloaded meanwhile), which takes
  /// as long as the file is big: never call it on the bus thread.
  std::shared_ptr<const StoredTask> get(const std::string& id);
  /// True if a task with this id exists: known, or a valid file is there (of which only the
  /// summary is read, a few KB).
  bool contains(const std::string& id);
  /// Deletes a task (file and memory); false if there was none. Throws StorageError on I/O or
  /// if the directory is read-only (the task stays).
  bool remove(const std::string& id);
  /// Takes in what other processes changed in the directory since the last call: new and
  /// rewritten task files become known (their summaries are read, never their embeddings;
  /// a rewritten one loaded is unloaded), removed ones forgotten; true if the library
  /// changed. One stat of the directory when nothing changed (its modification time), so it
  /// can run every second. Then unloads what the budget requires.
  bool refresh();
  /// Summaries of every task, sorted by id.
  std::vector<uvd::task_info_t> list() const;
  /// Number of tasks.
  int size() const;
  /// Bytes of the tasks loaded now (StoredTask::memory_bytes()), and how many are loaded.
  /// loaded_bytes() never waits for the store's lock (MemoryBudget asks it on the bus thread).
  std::size_t loaded_bytes() const { return loaded_bytes_.load(std::memory_order_relaxed); }
  int loaded_count() const;
  /// The directory holding the task files.
  const std::filesystem::path& directory() const { return directory_; }

  /// Reads one task file; throws StorageError naming the file and the reason.
  static uvd::task_t read_file(const std::filesystem::path& path);

 private:
  /// What tells one version of a task file from another: inode, modification time, size.
  struct FileStamp {
    std::uint64_t inode = 0;
    std::int64_t mtime_ns = 0;
    std::int64_t size = 0;
    bool operator==(const FileStamp& o) const {
      return inode == o.inode && mtime_ns == o.mtime_ns && size == o.size;
    }
  };
  /// What the store knows of one task file.
  struct Entry {
    FileStamp stamp;
    uvd::task_info_t info;
    std::shared_ptr<const StoredTask> task;  ///< Null while not loaded.
    std::uint64_t last_used = 0;             ///< use_clock_ at its last get() or put()
  };

  /// The stamp of the file at `path`, or nullopt if there is none.
  static std::optional<FileStamp> stamp_of(const std::filesystem::path& path);
  std::filesystem::path path_of(const std::string& id) const;
  /// Moves the written `temporary` to `final_path` unless a file is there (put()); throws
  /// TaskExistsError if one is, StorageError on I/O. The caller removes the temporary.
  void create_from(const std::filesystem::path& temporary, const std::filesystem::path& final_path);
  /// Removes (if `remove_temporaries`) or leaves the leftover temporaries of the directory
  /// (constructor only).
  void handle_temporaries(bool remove_temporaries);
  /// Reads the summary of the task file of `id`; nullopt if there is none, or if it is
  /// unreadable (logged).
  std::optional<Entry> read_summary(const std::string& id) const;
  /// Reads the whole task file of `id`; null if there is none, or if it is unreadable (logged).
  std::shared_ptr<const StoredTask> load(const std::string& id) const;
  /// Unloads the least recently used tasks nobody else holds until the loaded ones fit in
  /// max_loaded_bytes_; `keep` stays. Sets loaded_bytes_. Called with mutex_ held.
  void unload_over_budget(const std::string& keep);

  std::filesystem::path directory_;
  std::string temporary_tag_;  // HOST-PID: temporaries of daemons sharing it never collide
  mutable std::mutex mutex_;
  std::size_t max_loaded_bytes_;
  std::map<std::string, Entry> tasks_;
  std::uint64_t use_clock_ = 0;
  std::atomic<std::size_t> loaded_bytes_{0};  // the sum over tasks_, set by unload_over_budget()
  std::int64_t scanned_mtime_ns_ = -1;        // the directory's at the last refresh()
  bool scanned_recent_change_ = true;         // that change was under 2 s old (may hide another)
  std::atomic<std::uint64_t> write_counter_{0};
  std::atomic<bool> warned_no_renameat2_{false};  // each fallback of put() is logged once
  std::atomic<bool> warned_no_link_{false};
};

}  // namespace uvd::uvdd
