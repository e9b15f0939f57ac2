/// @file Bus options of the CLI.

#include "clients/cli/bus_options.h"

#include <algorithm>

#include "clients/cli/commands.h"
#include "proto_lcm/modes.h"

namespace uvd::cli {

void add_bus_options(CLI::App* command, BusOptions& options) {
  command->add_option("--lcm-url", options.client.lcm_url, "LCM URL of uvdd's bus")
      ->capture_default_str();
  command->add_option("--prefix", options.client.prefix, "uvdd's channel prefix")
      ->capture_default_str();
  command->add_option("--timeout", options.timeout_s, "Seconds to wait for each answer of uvdd")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

void add_mode_options(CLI::App* command, std::string& goal_mode, std::string& reward_mode) {
  command->add_option("--goal-mode", goal_mode, "Live: goal mode")
      ->capture_default_str()
      ->check(CLI::IsMember(proto::with_default_mode(proto::goal_mode_names())));
  command->add_option("--reward-mode", reward_mode, "Live: reward")
      ->capture_default_str()
      ->check(CLI::IsMember(proto::with_default_mode(proto::reward_mode_names())));
}

std::unique_ptr<client::Client> connect(const BusOptions& options) {
  try {
    return std::make_unique<client::Client>(options.client);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--lcm-url: ") + e.what());
  }
}

std::chrono::milliseconds timeout_of(const BusOptions& options) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(options.timeout_s * 1000));
}

std::chrono::milliseconds resend_every_of(const BusOptions& options) {
  return std::clamp(timeout_of(options) / 5, std::chrono::milliseconds(100),
                    std::chrono::milliseconds(1000));
}

}  // namespace uvd::cli
