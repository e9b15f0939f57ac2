#pragma once
/// @file spdlog set-up for uvdd.

#include <string>

namespace uvd::uvdd {

/// Logs to stderr at `level` (trace|debug|info|warn|error|critical|off).
void setup_logging(const std::string& level);

}  // namespace uvd::uvdd
