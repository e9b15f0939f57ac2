#pragma once
/// @file Options shared by the commands that talk to uvdd over the bus.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "clients/lib/uvd_client.h"

namespace uvd::cli {

/// Where uvdd is and how long to wait for it.
struct BusOptions {
  client::ClientOptions client;  ///< --lcm-url, --prefix
  double timeout_s = 10;         ///< --timeout
};

/// Registers --lcm-url, --prefix and --timeout on `command`.
void add_bus_options(CLI::App* command, BusOptions& options);

/// Registers --goal-mode and --reward-mode (a live stream's modes; "default": the daemon's).
void add_mode_options(CLI::App* command, std::string& goal_mode, std::string& reward_mode);

/// Connects; throws InputError naming --lcm-url if LCM cannot start.
std::unique_ptr<client::Client> connect(const BusOptions& options);

/// --timeout as a duration.
std::chrono::milliseconds timeout_of(const BusOptions& options);
/// How often a confirmed command (SET_TASK) is sent again within timeout_of(): a fifth of it,
/// between 100 ms and 1 s, so even a short --timeout has several tries on a lossy network.
std::chrono::milliseconds resend_every_of(const BusOptions& options);

}  // namespace uvd::cli
