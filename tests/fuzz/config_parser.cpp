/// @file Fuzz target: the TOML config reader and uvdd's command line with --config naming a
/// file of the bytes (every option's own checks, then the config's).

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon/options/toml.h"
#include "daemon/uvdd/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    (void)uvd::options::read_config_entries(in, "fuzz.toml");
  } catch (const uvd::options::ConfigFileError&) {
  }
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("uvd_fuzz_config_" + std::to_string(::getpid()) + ".toml"))
                                      .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  const char* argv[] = {"uvdd", "--config", path.c_str()};
  std::ostringstream out, err;
  const uvd::uvdd::ParseOutcome outcome = uvd::uvdd::parse_command_line(3, argv, out, err);
  // Either a config to run with or a refusal with a reason.
  if (!outcome.config && outcome.exit_code != 0 && err.str().empty()) std::abort();
  if (outcome.config) {
    // A range check alone lets NaN through (every comparison with it is false). Strings are
    // quoted with newlines escaped, so only a number prints as " = nan" at the end of a line.
    const std::string printed = uvd::uvdd::format_config(*outcome.config);
    if (printed.find(" = nan\n") != std::string::npos ||
        printed.find(" = -nan\n") != std::string::npos)
      std::abort();
  }
  std::filesystem::remove(path);
  return 0;
}
