/// @file Fuzz target: raw bytes published on uvdd's FRAME_EMBEDDING channel
/// (uvd.frame_embedding_t), with a demo open on stream kDemoStream and stream kLiveStream
/// following kTaskId, so that embeddings reach the wire check, the field checks, the demo
/// recorder and the live follower.

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_daemon.h"
#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uvd::fuzz;
  static FuzzDaemon daemon("frame_embedding_message");
  const auto& ch = daemon.channels();
  static const std::vector<std::uint8_t> begin_demo =
      encoded(control_message(kDemoStream, uvd::control_t::COMMAND_BEGIN_DEMO, kDemoEpisode));
  static const std::vector<std::uint8_t> set_task =
      encoded(control_message(kLiveStream, uvd::control_t::COMMAND_SET_TASK, "", kTaskId));
  daemon.run({{ch.control, begin_demo},
              {ch.control, set_task},
              {ch.frame_embedding, std::vector<std::uint8_t>(data, data + size)}});
  return 0;
}
