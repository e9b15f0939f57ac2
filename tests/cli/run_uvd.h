#pragma once
/// @file Running the real `uvd` binary (UVD_CLI) from the CLI tests.

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace uvd::testing {

/// What one run of `uvd` gave.
struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `env uvd args` (env: assignments such as "XDG_DATA_HOME=/tmp/x", or empty), capturing
/// stdout, stderr (through `err_file`) and the exit code.
inline Result run_uvd(const std::string& args, const std::string& err_file,
                      const std::string& env = "") {
  const std::string command = env + " " + std::string(UVD_CLI) + " " + args + " 2>" + err_file;
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  result.err.assign(std::istreambuf_iterator<char>(err), {});
  return result;
}

}  // namespace uvd::testing
