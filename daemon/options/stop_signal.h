#pragma once
/// @file SIGINT/SIGTERM as a stop request that a program's main loop polls (uvdd, uvd-sim
/// expert, uvd-policy run).

namespace uvd::options {

/// Installs handlers for SIGINT and SIGTERM that only set a flag.
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived.
bool stop_requested();

}  // namespace uvd::options
