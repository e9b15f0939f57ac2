/// @file Fuzz target: raw bytes published on uvdd's FRAME_EMBEDDING channel
/// (uvd.frame_embedding_t), with a demo open on stream kDemoStream and stream kLiveStream
/// following kTaskId, so that embeddings reach the wire check, the field checks, the demo
/// recorder and the live follower.

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_daemon.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static uvd::fuzz::FuzzDaemon daemon("frame_embedding_message");
  daemon.run_with_demo_and_task(daemon.channels().frame_embedding, data, size);
  return 0;
}
