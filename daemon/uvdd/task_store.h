#pragma once
/// @file The task library under --data-dir: one file per task, written atomically, reloaded
/// on start.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/core/embeddings.h"
#include "uvd/task_info_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::uvdd {

/// A task file could not be written, read or removed; the message names the file and reason.
struct StorageError : std::runtime_error {
  using std::runtime_error::runtime_error;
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

/// Tasks on disk, one `<id>.task` file each (the LCM encoding of uvd::task_t). Thread-safe.
class TaskStore {
 public:
  /// Opens (creating if needed) `data_dir`/tasks, removes leftover temporary files and loads
  /// every task; unreadable ones are logged and skipped. A directory that cannot be written
  /// (read-only file system, no permission) is served read-only: its tasks (none if a
  /// read-only data directory has no tasks directory) are loaded, its leftover temporaries
  /// left in place (they are never loaded), and a warning is logged. Throws StorageError if
  /// the directory cannot be created (other than read-only) or read.
  explicit TaskStore(const std::filesystem::path& data_dir);

  /// Writes a task atomically (temporary file, fsync, rename, fsync of the directory) and
  /// makes it visible. Throws std::invalid_argument for a bad record, StorageError on I/O (the
  /// temporary file is removed at once, so a full disk gets its space back) or if the
  /// directory is read-only (the message names the directory and says "read-only").
  std::shared_ptr<const StoredTask> put(uvd::task_t record);
  /// The task with this id, or null.
  std::shared_ptr<const StoredTask> get(const std::string& id) const;
  /// True if a task with this id exists.
  bool contains(const std::string& id) const;
  /// Deletes a task (file and memory); false if there was none. Throws StorageError on I/O or
  /// if the directory is read-only (the task stays).
  bool remove(const std::string& id);
  /// Summaries of every task, sorted by id.
  std::vector<uvd::task_info_t> list() const;
  /// Number of tasks.
  int size() const;
  /// The directory holding the task files.
  const std::filesystem::path& directory() const { return directory_; }

  /// Reads one task file; throws StorageError naming the file and the reason.
  static uvd::task_t read_file(const std::filesystem::path& path);

 private:
  std::filesystem::path path_of(const std::string& id) const;
  /// Loads every task file of the directory (constructor only); leftover temporaries are
  /// removed if `remove_temporaries`, else left alone.
  void load_tasks(bool remove_temporaries);

  std::filesystem::path directory_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const StoredTask>> tasks_;
  std::atomic<std::uint64_t> write_counter_{0};
};

}  // namespace uvd::uvdd
