/// @file Fuzz target: the task-file loader (read_file, which validates) and the matrices built
/// from what it accepts.

#include "proto_lcm/task_file.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "daemon/uvdd/task_store.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uvd::uvdd;
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("uvd_fuzz_task_" + std::to_string(::getpid()) + ".task");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    uvd::task_t record = TaskStore::read_file(path);
    uvd::proto::validate_task(record);  // read_file validated it: must not throw now
    const uvd::task_info_t info = task_info(record);
    const auto task = make_stored_task(std::move(record));
    if (task->frames.rows() != info.num_frames || task->subgoals.rows() != info.num_subgoals)
      std::abort();
  } catch (const StorageError&) {
  }
  std::filesystem::remove(path);
  return 0;
}
