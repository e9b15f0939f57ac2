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

/// A stored task with its matrices ready for the core.
struct StoredTask {
  uvd::task_t record;        ///< What is on disk.
  Embeddings frames;         ///< Embedding of every demo frame (num_frames x dim).
  Embeddings subgoals;       ///< Embeddings of the subgoal frames (num_subgoals x dim).
  std::vector<int> budgets;  ///< Budget of each subgoal.
  std::vector<int> labels;   ///< Subgoal index of every demo frame.
};

/// Builds the matrices of a validated record (proto::validate_task).
std::shared_ptr<const StoredTask> make_stored_task(uvd::task_t record);

/// The summary of a task published on the TASKS channel.
uvd::task_info_t task_info(const uvd::task_t& record);

class TaskStore;
/// The TASKS message: the summary of every task in `store`, stamped now.
uvd::task_list_t task_list(const TaskStore& store);

/// Tasks on disk, one `<id>.task` file each (the LCM encoding of uvd::task_t). Thread-safe.
/// Several daemons may share one data directory (on one host, or on several through a shared
/// file system): each sees the others' tasks through get() and refresh().
class TaskStore {
 public:
  /// Opens (creating if needed) `data_dir`/tasks, removes leftover temporary files (those
  /// older than a minute: a younger one may be another daemon's write in progress) and loads
  /// every task; unreadable ones are logged and skipped. A directory that cannot be written
  /// (read-only file system, no permission) is served read-only: its tasks (none if a
  /// read-only data directory has no tasks directory) are loaded, its leftover temporaries
  /// left in place (they are never loaded), and a warning is logged. Throws StorageError if
  /// the directory cannot be created (other than read-only) or read.
  explicit TaskStore(const std::filesystem::path& data_dir);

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
  /// The task with this id, or null. One stored by another process since the last refresh()
  /// is read from its file.
  std::shared_ptr<const StoredTask> get(const std::string& id);
  /// True if a task with this id exists.
  bool contains(const std::string& id);
  /// Deletes a task (file and memory); false if there was none. Throws StorageError on I/O or
  /// if the directory is read-only (the task stays).
  bool remove(const std::string& id);
  /// Takes in what other processes changed in the directory since the last call (new and
  /// rewritten task files are read, removed ones forgotten); true if the library changed. One
  /// stat of the directory when nothing changed (its modification time), so it can run every
  /// second.
  bool refresh();
  /// Summaries of every task, sorted by id.
  std::vector<uvd::task_info_t> list() const;
  /// Number of tasks.
  int size() const;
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
  struct Loaded {
    std::shared_ptr<const StoredTask> task;
    FileStamp stamp;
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
  /// Reads the task file of `id`; nullopt if there is none, or if it is unreadable (logged).
  std::optional<Loaded> load(const std::string& id) const;

  std::filesystem::path directory_;
  std::string temporary_tag_;  // HOST-PID: temporaries of daemons sharing it never collide
  mutable std::mutex mutex_;
  std::map<std::string, Loaded> tasks_;
  std::int64_t scanned_mtime_ns_ = -1;  // the directory's at the last refresh()
  bool scanned_recent_change_ = true;   // that change was under 2 s old (may hide another)
  std::atomic<std::uint64_t> write_counter_{0};
  std::atomic<bool> warned_no_renameat2_{false};  // each fallback of put() is logged once
  std::atomic<bool> warned_no_link_{false};
};

}  // namespace uvd::uvdd
