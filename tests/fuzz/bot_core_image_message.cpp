/// @file Fuzz target: raw bytes published on a bot_core.image_t channel that uvdd serves as
/// stream kBotCoreStream, which follows kTaskId.

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_daemon.h"
#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uvd::fuzz;
  static FuzzDaemon daemon("bot_core_image_message", [](uvd::uvdd::Config& config) {
    config.bot_core = {std::string(kBotCoreChannel) + "=" + kBotCoreStream};
  });
  static const std::vector<std::uint8_t> set_task =
      encoded(control_message(kBotCoreStream, uvd::control_t::COMMAND_SET_TASK, "", kTaskId));
  daemon.run({{daemon.channels().control, set_task},
              {kBotCoreChannel, std::vector<std::uint8_t>(data, data + size)}});
  return 0;
}
