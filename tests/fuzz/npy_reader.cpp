/// @file Fuzz target: the .npy reader (embeddings and integer vectors) on a file of the bytes.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "daemon/io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("uvd_fuzz_npy_" + std::to_string(::getpid())))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)uvd::io::read_embeddings_npy(path);
  } catch (const uvd::io::NpyError&) {
  }
  try {
    (void)uvd::io::read_int_vector_npy(path);
  } catch (const uvd::io::NpyError&) {
  }
  std::filesystem::remove(path);
  return 0;
}
