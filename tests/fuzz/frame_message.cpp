/// @file Fuzz target: raw bytes published on uvdd's FRAME channel (uvd.frame_t), with a demo
/// open on stream kDemoStream and stream kLiveStream following kTaskId, so that frames reach
/// the wire check, the decoder, the demo recorder and the live follower.

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_daemon.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static uvd::fuzz::FuzzDaemon daemon("frame_message");
  daemon.run_with_demo_and_task(daemon.channels().frame, data, size);
  return 0;
}
