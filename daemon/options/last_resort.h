#pragma once
/// @file The last-resort handler of every program's main(): whatever escapes the program's
/// own error handling is printed with its reason and becomes a non-zero exit, not an abort.

#include <functional>

namespace uvd::options {

/// Exit code of a program that stopped on an unexpected error.
inline constexpr int kUnexpectedErrorExit = 1;

/// Runs `body` (the rest of main) and returns its exit code. An exception escaping it is
/// printed on stderr as "PROGRAM: error: REASON" ("out of memory" for std::bad_alloc) and
/// turns into kUnexpectedErrorExit.
int run_main(const char* program, const std::function<int()>& body) noexcept;

}  // namespace uvd::options
