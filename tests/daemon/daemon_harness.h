#pragma once
/// @file An in-process uvdd on a memq:// bus with a client on the same bus, a temporary data
/// directory and the real pixel encoder.

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <memory>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "daemon/uvdd/config.h"
#include "daemon/uvdd/daemon.h"
#include "daemon/uvdd/task_store.h"

namespace uvd::uvdd::testing {

/// The daemon, its store and a client, all in this process.
struct Harness {
  std::filesystem::path dir;
  Config config;
  std::unique_ptr<bus::Bus> bus;
  std::unique_ptr<encode::Encoder> encoder;
  std::unique_ptr<TaskStore> store;
  std::unique_ptr<Daemon> daemon;
  std::unique_ptr<client::Client> client;
  std::vector<uvd::error_t> errors;

  /// `tweak` adjusts the default config before the daemon starts.
  explicit Harness(const std::string& name, const std::function<void(Config&)>& tweak = {}) {
    dir = std::filesystem::temp_directory_path() /
          ("uvd_daemon_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    config = default_config();
    config.data_dir = dir.string();
    config.log_level = "warn";
    if (tweak) tweak(config);
    bus = bus::make_lcm_bus("memq://");
    encoder = encode::make_encoder(config.encoder);
    store = std::make_unique<TaskStore>(dir);
    daemon = std::make_unique<Daemon>(config, *bus, *encoder, *store);
    client = std::make_unique<client::Client>(*bus, config.prefix);
    client->on_error([this](const uvd::error_t& e) { errors.push_back(e); });
  }
  ~Harness() {
    client.reset();
    daemon.reset();
    std::filesystem::remove_all(dir);
  }

  /// Pumps the shared bus until `done()` or `seconds` passed; returns done().
  bool pump_until(const std::function<bool()>& done, double seconds = 20) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done() && std::chrono::steady_clock::now() < deadline) daemon->poll(5);
    return done();
  }

  /// The first error with this code (pumping until it arrives), or null.
  const uvd::error_t* wait_error(const std::string& code, double seconds = 10) {
    const uvd::error_t* found = nullptr;
    pump_until(
        [&] {
          for (const auto& e : errors)
            if (e.code == code) found = &e;
          return found != nullptr;
        },
        seconds);
    return found;
  }
};

}  // namespace uvd::uvdd::testing
