/// @file The last-resort handler turns an escaping exception into a message and exit code 1.

#include "daemon/options/last_resort.h"

#include <gtest/gtest.h>

#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace uvd::options {
namespace {

// run_main's exit code, with what it printed on stderr in `err`.
int run_capturing(const std::function<int()>& body, std::string& err) {
  std::ostringstream captured;
  std::streambuf* old = std::cerr.rdbuf(captured.rdbuf());
  const int code = run_main("prog", body);
  std::cerr.rdbuf(old);
  err = captured.str();
  return code;
}

TEST(LastResort, PassesTheBodysExitCode) {
  std::string err;
  EXPECT_EQ(run_capturing([] { return 3; }, err), 3);
  EXPECT_EQ(err, "");
}

TEST(LastResort, EscapingExceptionsArePrintedAndExitNonZero) {
  std::string err;
  EXPECT_EQ(run_capturing([]() -> int { throw std::bad_alloc(); }, err), kUnexpectedErrorExit);
  EXPECT_EQ(err, "prog: error: out of memory (std::bad_alloc)\n");
  EXPECT_EQ(run_capturing([]() -> int { throw std::runtime_error("disk on fire"); }, err), 1);
  EXPECT_EQ(err, "prog: error: disk on fire\n");
  EXPECT_EQ(run_capturing([]() -> int { throw 42; }, err), 1);
  EXPECT_EQ(err, "prog: error: unknown exception\n");
}

}  // namespace
}  // namespace uvd::options
