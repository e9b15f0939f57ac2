#pragma once
/// @file spdlog set-up for uvdd.

#include <spdlog/formatter.h>

#include <memory>
#include <string>

namespace uvd::uvdd {

/// The pattern of uvdd's log lines (spdlog's syntax).
inline constexpr const char* kLogPattern = "%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v";

/// The formatter of uvdd's log lines: `pattern`, with every control character and every byte
/// that is not UTF-8 of the message written as \xNN (proto::escape_unprintable), so that no
/// input (an id, a decoder's message) breaks a line, forges one or reaches the terminal raw.
std::unique_ptr<spdlog::formatter> log_formatter(const std::string& pattern = kLogPattern);

/// Logs to stderr at `level` (trace|debug|info|warn|error|critical|off), through
/// log_formatter().
void setup_logging(const std::string& level);

}  // namespace uvd::uvdd
