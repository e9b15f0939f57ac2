/// @file TaskStore: atomic task files.

#include "daemon/uvdd/task_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>

#include "daemon/bus/bus.h"
#include "daemon/uvdd/host_name.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/task_file.h"

namespace uvd::uvdd {
namespace fs = std::filesystem;
namespace {

constexpr const char* kTemporaryExtension = ".tmp";
// A temporary younger than this may be a write in progress of another daemon sharing the
// directory (a write takes milliseconds); an older one was left by a crash.
constexpr auto kTemporaryMinAge = std::chrono::minutes(1);
// File systems stamp modification times with a coarse clock: a directory changed this
// recently may change again within the same stamp, so it is listed once more.
constexpr std::int64_t kRecentChangeNs = 2'000'000'000;

std::int64_t ns_of(const struct timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

std::string errno_text() { return std::strerror(errno); }

void fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw StorageError(fmt::format("{}: cannot open: {}", path.string(), errno_text()));
  const int status = ::fsync(fd);
  const std::string reason = errno_text();
  ::close(fd);
  if (status != 0) throw StorageError(fmt::format("{}: fsync failed: {}", path.string(), reason));
}

void write_all(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StorageError(fmt::format("{}: cannot create: {}", path.string(), errno_text()));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = errno_text();
      ::close(fd);
      throw StorageError(fmt::format("{}: write failed: {}", path.string(), reason));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string reason = errno_text();
    ::close(fd);
    throw StorageError(fmt::format("{}: fsync failed: {}", path.string(), reason));
  }
  if (::close(fd) != 0)
    throw StorageError(fmt::format("{}: close failed: {}", path.string(), errno_text()));
}

// Why `directory` cannot be written (a read-only file system, no permission), or nothing if
// it can; creates it if it is missing. Throws StorageError if it cannot be created otherwise.
std::optional<std::string> write_problem(const fs::path& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec == std::errc::read_only_file_system) return ec.message();
  if (ec)
    throw StorageError(fmt::format("{}: cannot create: {}", directory.string(), ec.message()));
  if (::access(directory.c_str(), W_OK) == 0) return std::nullopt;
  return errno_text();
}

// Throws StorageError if `directory` cannot be written; `what` says what was refused.
void require_writable(const fs::path& directory, const std::string& what) {
  if (auto problem = write_problem(directory))
    throw StorageError(fmt::format("{}: read-only ({}): {}", directory.string(), *problem, what));
}

// Removes a file that must not stay (a temporary of a failed write); a failure is logged.
void remove_quietly(const fs::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    spdlog::warn("tasks: cannot remove {}: {}", path.string(), errno_text());
}

}  // namespace

std::shared_ptr<const StoredTask> make_stored_task(uvd::task_t record) {
  auto task = std::make_shared<StoredTask>();
  task->frames.resize(record.num_frames, record.dim);
  for (int t = 0; t < record.num_frames; ++t) {
    for (int j = 0; j < record.dim; ++j) task->frames(t, j) = record.embeddings[t][j];
    std::vector<float>().swap(record.embeddings[t]);  // each row is held once
  }
  record.embeddings.clear();
  record.embeddings.shrink_to_fit();
  task->subgoals.resize(record.num_subgoals, record.dim);
  for (int k = 0; k < record.num_subgoals; ++k)
    task->subgoals.row(k) = task->frames.row(record.subgoals[k]);
  task->budgets.assign(record.budgets.begin(), record.budgets.end());
  task->labels.assign(record.labels.begin(), record.labels.end());
  task->record = std::move(record);
  return task;
}

std::size_t StoredTask::memory_bytes() const {
  std::size_t bytes = sizeof(StoredTask) + sizeof(float) * (frames.size() + subgoals.size());
  for (const auto& thumbnail : record.thumbnails) bytes += thumbnail.data.size();
  bytes += sizeof(int) * (record.frame_indices.size() + record.labels.size() + labels.size() +
                          record.missing_frames.size());
  return bytes;
}

uvd::task_info_t task_info(const uvd::task_t& r) {
  uvd::task_info_t info{};
  info.id = r.id;
  info.encoder = r.encoder;
  info.dim = r.dim;
  info.num_frames = r.num_frames;
  info.created_utime = r.created_utime;
  info.num_subgoals = r.num_subgoals;
  info.subgoals = r.subgoals;
  info.budgets = r.budgets;
  return info;
}

uvd::task_list_t task_list(const TaskStore& store) {
  uvd::task_list_t list{};
  list.utime = bus::now_utime();
  list.tasks = store.list();
  list.num_tasks = static_cast<int>(list.tasks.size());
  return list;
}

TaskStore::TaskStore(const fs::path& data_dir, std::size_t max_loaded_bytes)
    : directory_(data_dir / proto::kTasksSubdir),
      temporary_tag_(fmt::format("{}-{}", host_name(), ::getpid())),
      max_loaded_bytes_(max_loaded_bytes) {
  const std::optional<std::string> read_only = write_problem(directory_);
  // A read-only data directory may have no tasks directory: then it has no tasks.
  std::error_code ec;
  if (fs::exists(directory_, ec)) {
    handle_temporaries(!read_only);
    refresh();
  }
  if (ec) throw StorageError(fmt::format("{}: cannot open: {}", directory_.string(), ec.message()));
  spdlog::info("tasks: {} in {} (each loaded when first needed; up to {} MiB kept loaded)",
               tasks_.size(), fs::absolute(directory_).string(), max_loaded_bytes_ >> 20);
  if (read_only)
    spdlog::warn(
        "tasks: {} is read-only ({}): serving its {} tasks; new tasks cannot be stored "
        "and none can be deleted",
        directory_.string(), *read_only, tasks_.size());
}

void TaskStore::handle_temporaries(bool remove_temporaries) {
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    const fs::path& path = entry.path();
    if (path.extension() != kTemporaryExtension) continue;
    // A write that never reached its rename: the task was never announced, never loaded.
    std::error_code time_error;
    const auto written = fs::last_write_time(path, time_error);
    if (!remove_temporaries) {
      spdlog::warn("tasks: leaving unfinished write {} (read-only; never loaded)", path.string());
    } else if (!time_error && now - written < kTemporaryMinAge) {
      spdlog::info("tasks: leaving {} (under a minute old: another daemon may be writing it)",
                   path.string());
    } else {
      spdlog::warn("tasks: removing unfinished write {}", path.string());
      remove_quietly(path);
    }
  }
  if (ec) throw StorageError(fmt::format("{}: cannot list: {}", directory_.string(), ec.message()));
}

std::optional<TaskStore::Entry> TaskStore::read_summary(const std::string& id) const {
  const fs::path path = path_of(id);
  const std::optional<FileStamp> stamp = stamp_of(path);
  if (!stamp) return std::nullopt;  // not there (or removed meanwhile)
  try {
    uvd::task_info_t info = proto::read_task_summary(path.string());
    if (info.id != id)
      throw StorageError(fmt::format("{}: holds task '{}'", path.string(), info.id));
    return Entry{*stamp, std::move(info), nullptr, 0};
  } catch (const std::exception& e) {
    spdlog::error("tasks: skipping {}: {}", path.string(), e.what());
    return std::nullopt;
  }
}

std::shared_ptr<const StoredTask> TaskStore::load(const std::string& id) const {
  const fs::path path = path_of(id);
  if (!stamp_of(path)) return nullptr;  // not there (or removed meanwhile)
  try {
    uvd::task_t record = read_file(path);
    if (record.id != id)
      throw StorageError(fmt::format("{}: holds task '{}'", path.string(), record.id));
    return make_stored_task(std::move(record));
  } catch (const std::exception& e) {
    spdlog::error("tasks: cannot load {}: {}", path.string(), e.what());
    return nullptr;
  }
}

bool TaskStore::refresh() {
  struct stat dir {};
  if (::stat(directory_.c_str(), &dir) != 0) return false;
  const std::int64_t mtime = ns_of(dir.st_mtim);
  std::map<std::string, FileStamp> known;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    unload_over_budget("");  // what streams stopped holding since
    if (mtime == scanned_mtime_ns_ && !scanned_recent_change_) return false;
    for (const auto& [id, entry] : tasks_) known[id] = entry.stamp;
  }
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
  // Read outside the lock: get() and list() go on meanwhile.
  std::map<std::string, FileStamp> on_disk;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    const fs::path& path = entry.path();
    const std::string id = path.stem().string();
    if (path.extension() != proto::kTaskFileExtension || proto::task_id_problem(id)) continue;
    if (const std::optional<FileStamp> stamp = stamp_of(path)) on_disk[id] = *stamp;
  }
  if (ec) {
    spdlog::warn("tasks: cannot list {}: {}", directory_.string(), ec.message());
    return false;
  }
  std::map<std::string, Entry> fresh;
  for (const auto& [id, stamp] : on_disk) {
    const auto it = known.find(id);
    if (it != known.end() && it->second == stamp) continue;
    if (auto summary = read_summary(id)) fresh[id] = std::move(*summary);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  bool changed = !fresh.empty();
  for (auto& [id, entry] : fresh) {
    Entry& slot = tasks_[id];
    if (slot.stamp == entry.stamp && slot.task) continue;  // put() here meanwhile
    slot = std::move(entry);  // new, or rewritten: the old version is unloaded
  }
  for (auto it = tasks_.begin(); it != tasks_.end();) {
    // A task put() after the listing is kept: only one whose file is gone is forgotten.
    if (on_disk.count(it->first) != 0 || fs::exists(path_of(it->first))) {
      ++it;
      continue;
    }
    it = tasks_.erase(it);
    changed = true;
  }
  scanned_mtime_ns_ = mtime;
  scanned_recent_change_ = now - mtime < kRecentChangeNs;
  if (changed) unload_over_budget("");  // counts what was replaced or forgotten no more
  return changed;
}

uvd::task_t TaskStore::read_file(const fs::path& path) {
  try {
    return proto::read_task_file(path.string());
  } catch (const proto::TaskFileError& e) {
    throw StorageError(e.what());
  }
}

std::optional<TaskStore::FileStamp> TaskStore::stamp_of(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileStamp{static_cast<std::uint64_t>(st.st_ino), ns_of(st.st_mtim),
                   static_cast<std::int64_t>(st.st_size)};
}

fs::path TaskStore::path_of(const std::string& id) const {
  return directory_ / (id + proto::kTaskFileExtension);
}

std::shared_ptr<const StoredTask> TaskStore::put(uvd::task_t record) {
  proto::validate_task(record);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(record.getEncodedSize()));
  record.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  const fs::path final_path = path_of(record.id);
  require_writable(directory_, "new tasks cannot be stored");
  // Task ids never start with '.', so temporary names cannot collide with a task file.
  const fs::path temporary = directory_ / fmt::format(".{}.{}-{}{}", record.id, temporary_tag_,
                                                      ++write_counter_, kTemporaryExtension);
  try {
    write_all(temporary, bytes);
  } catch (const StorageError&) {
    remove_quietly(temporary);  // a full disk gets its space back at once
    throw;
  }
  try {
    create_from(temporary, final_path);
  } catch (const StorageError&) {
    remove_quietly(temporary);
    throw;
  }
  fsync_path(directory_, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const FileStamp stamp = stamp_of(final_path).value_or(FileStamp{});
  auto task = make_stored_task(std::move(record));
  std::lock_guard<std::mutex> lock(mutex_);
  tasks_[task->record.id] = {stamp, task_info(task->record), task, ++use_clock_};
  unload_over_budget(task->record.id);
  return task;
}

void TaskStore::create_from(const fs::path& temporary, const fs::path& final_path) {
  const auto exists = [&] {
    return TaskExistsError(
        fmt::format("{}: task '{}' exists already (stored by this or another daemon sharing the "
                    "directory); it is never overwritten",
                    final_path.string(), final_path.stem().string()));
  };
  if (::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, final_path.c_str(), RENAME_NOREPLACE) == 0)
    return;
  if (errno == EEXIST) throw exists();
  if (errno != EINVAL && errno != ENOSYS && errno != EOPNOTSUPP)
    throw StorageError(fmt::format("{}: rename failed: {}", final_path.string(), errno_text()));
  if (!warned_no_renameat2_.exchange(true))
    spdlog::warn(
        "tasks: {} has no renameat2(RENAME_NOREPLACE) ({}): new task files are made with "
        "link() then unlink() instead",
        directory_.string(), errno_text());
  if (::link(temporary.c_str(), final_path.c_str()) == 0) {
    remove_quietly(temporary);
    return;
  }
  if (errno == EEXIST) throw exists();
  if (errno != EPERM && errno != EOPNOTSUPP && errno != ENOSYS && errno != EMLINK)
    throw StorageError(fmt::format("{}: link failed: {}", final_path.string(), errno_text()));
  if (!warned_no_link_.exchange(true))
    spdlog::warn(
        "tasks: {} has no hard links either ({}): a new task file is renamed into place after "
        "a check that none exists, so two daemons storing one id at the same instant may "
        "replace one",
        directory_.string(), errno_text());
  if (stamp_of(final_path)) throw exists();
  if (::rename(temporary.c_str(), final_path.c_str()) != 0)
    throw StorageError(fmt::format("{}: rename failed: {}", final_path.string(), errno_text()));
}

std::shared_ptr<const StoredTask> TaskStore::get(const std::string& id) {
  if (proto::task_id_problem(id)) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = tasks_.find(id);
    if (it != tasks_.end() && it->second.task) {
      it->second.last_used = ++use_clock_;
      return it->second.task;
    }
  }
  // Not loaded (or stored by another daemon sharing the directory since the last refresh()):
  // read outside the lock.
  const std::optional<FileStamp> stamp = stamp_of(path_of(id));
  std::shared_ptr<const StoredTask> task = load(id);
  if (!task || !stamp) return nullptr;
  std::lock_guard<std::mutex> lock(mutex_);
  Entry& entry = tasks_[id];
  if (!entry.task) {  // else another thread loaded it meanwhile: one copy is kept
    entry.stamp = *stamp;
    entry.info = task_info(task->record);
    entry.task = std::move(task);
  }
  entry.last_used = ++use_clock_;
  unload_over_budget(id);
  return entry.task;
}

bool TaskStore::contains(const std::string& id) {
  if (proto::task_id_problem(id)) return false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (tasks_.count(id) != 0) return true;
  }
  // Stored by another daemon sharing the directory since the last refresh()?
  std::optional<Entry> summary = read_summary(id);
  if (!summary) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  tasks_.emplace(id, std::move(*summary));  // unless get() or refresh() took it in meanwhile
  return true;
}

void TaskStore::unload_over_budget(const std::string& keep) {
  std::size_t loaded = 0;
  for (const auto& [id, entry] : tasks_)
    if (entry.task) loaded += entry.task->memory_bytes();
  while (loaded > max_loaded_bytes_) {
    // The least recently used task only the store holds (use_count 1: no stream follows it,
    // no answer is being built from it).
    Entry* oldest = nullptr;
    for (auto& [id, entry] : tasks_)
      if (entry.task && id != keep && entry.task.use_count() == 1 &&
          (oldest == nullptr || entry.last_used < oldest->last_used))
        oldest = &entry;
    if (oldest == nullptr) break;  // the rest is in use
    loaded -= oldest->task->memory_bytes();
    spdlog::debug("tasks: unloading '{}' (max loaded bytes {})", oldest->info.id,
                  max_loaded_bytes_);
    oldest->task.reset();
  }
  loaded_bytes_.store(loaded, std::memory_order_relaxed);
}

bool TaskStore::remove(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = tasks_.find(id);
  if (it == tasks_.end()) return false;
  require_writable(directory_, fmt::format("task '{}' cannot be deleted", id));
  const fs::path path = path_of(id);
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    throw StorageError(fmt::format("{}: cannot delete: {}", path.string(), errno_text()));
  fsync_path(directory_, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  tasks_.erase(it);
  unload_over_budget("");  // counts it no more
  return true;
}

std::vector<uvd::task_info_t> TaskStore::list() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<uvd::task_info_t> out;
  for (const auto& [id, entry] : tasks_) out.push_back(entry.info);
  return out;
}

int TaskStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(tasks_.size());
}

int TaskStore::loaded_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(std::count_if(tasks_.begin(), tasks_.end(),
                                        [](const auto& kv) { return kv.second.task != nullptr; }));
}

}  // namespace uvd::uvdd
