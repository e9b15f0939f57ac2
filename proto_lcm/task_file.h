#pragma once
/// @file The task file: a stored task as uvdd keeps it on disk (DATA_DIR/tasks/<id>.task, the
/// LCM encoding of uvd.task_t), and the checks every reader applies before trusting one.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "uvd/task_info_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::proto {

/// Task files are DATA_DIR/kTasksSubdir/<id>kTaskFileExtension.
inline constexpr const char* kTasksSubdir = "tasks";
inline constexpr const char* kTaskFileExtension = ".task";

/// Largest thumbnail a reader decodes (uvdd writes them at most --thumbnail-size = 1024 pixels
/// a side): width * height.
inline constexpr std::int64_t kMaxThumbnailPixels = 1024 * 1024;

/// uvdd's default --data-dir, per user (the XDG base directories): $XDG_DATA_HOME/uvd when
/// that is an absolute path, else $HOME/.local/share/uvd, else "uvd-data" in the working
/// directory when HOME is not set either.
std::string default_data_dir();

/// A task file that cannot be read or is not a valid task; the message names the file and why.
struct TaskFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Checks the internal consistency of a task record (sizes, ranges, ids; the id and the encoder
/// are printable text); throws std::invalid_argument naming the field.
void validate_task(const uvd::task_t& record);

/// Reads and validates one task file. Its length fields are checked against the file's size
/// before decoding, so a corrupt file never allocates what it claims. Throws TaskFileError.
uvd::task_t read_task_file(const std::string& path);

/// Reads the summary of one task file (what uvd.task_info_t holds: ids, encoder, sizes,
/// subgoals, budgets) without its embeddings: the header, then, past the embedding rows, frame
/// indices and labels, the subgoal rows and budgets; a few KB of a file of any size. Checks the
/// LCM fingerprint, the file's size against the declared counts, and the ids, encoder and
/// subgoal rows as validate_task() does; the rest (labels, thumbnails) is checked when the
/// whole file is read. Throws TaskFileError naming the file and the reason.
uvd::task_info_t read_task_summary(const std::string& path);

}  // namespace uvd::proto
