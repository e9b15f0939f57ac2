/// @file uvdd: the Universal Visual Decomposer daemon.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "daemon/options/last_resort.h"
#include "daemon/options/stop_signal.h"
#include "daemon/uvdd/config.h"
#include "daemon/uvdd/daemon.h"
#include "daemon/uvdd/logging.h"
#include "daemon/uvdd/memory_budget.h"
#include "daemon/uvdd/task_store.h"

int main(int argc, char** argv) {
  return uvd::options::run_main("uvdd", [&] {
    using namespace uvd::uvdd;
    const ParseOutcome parsed = parse_command_line(argc, argv, std::cout, std::cerr);
    if (!parsed.config) return parsed.exit_code;
    const Config& config = *parsed.config;
    setup_logging(config.log_level);
    try {
      uvd::options::install_stop_handlers();
      uvd::encode::EncoderOptions encoder_options;
      encoder_options.threads = config.encoder_threads;
      std::unique_ptr<uvd::encode::Encoder> encoder;
      try {
        encoder = uvd::encode::make_encoder(config.encoder, encoder_options);
      } catch (const std::invalid_argument& e) {
        // An unknown kind or a model that does not load: a config error, exit 2 like the others.
        std::cerr << "uvdd: error: " << e.what() << "\n";
        return 2;
      }
      // Loaded tasks count in max-memory: at most a quarter of it, so that demos fit beside.
      const std::int64_t task_memory =
          std::min(config.max_task_memory, effective_max_memory(config.max_memory) / 4);
      TaskStore tasks(config.data_dir, static_cast<std::size_t>(task_memory));
      auto bus = uvd::bus::make_lcm_bus(config.lcm_url);
      Daemon daemon(config, *bus, *encoder, tasks);
      spdlog::info("uvdd: serving on {}", config.lcm_url);
      daemon.run(uvd::options::stop_requested);
    } catch (const std::exception& e) {
      spdlog::critical("uvdd: {}", e.what());
      return 1;
    }
    return 0;
  });
}
