#pragma once
/// @file SIGINT/SIGTERM as a stop request that the main loop polls.

namespace uvd::uvdd {

/// Installs handlers for SIGINT and SIGTERM that only set a flag.
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived.
bool stop_requested();

}  // namespace uvd::uvdd
