/// @file Fuzz target: raw bytes published on uvdd's CONTROL channel (uvd.control_t), followed
/// by a demo frame and a live frame of stream "fuzz", so that what the command set up (a demo,
/// a task to follow) is used.

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_daemon.h"
#include "tests/fuzz/fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uvd::fuzz;
  static FuzzDaemon daemon("control_message");
  const auto& ch = daemon.channels();
  static const std::vector<std::uint8_t> demo_frame =
      encoded(frame_message("fuzz", kDemoEpisode, 0, uvd::frame_t::ROLE_DEMO, test_image(32, 24, 1),
                            uvd::image_data_t::ENCODING_RGB8));
  static const std::vector<std::uint8_t> live_frame =
      encoded(frame_message("fuzz", "", 1, uvd::frame_t::ROLE_LIVE, test_image(32, 24, 2),
                            uvd::image_data_t::ENCODING_RGB8));
  daemon.run({{ch.control, std::vector<std::uint8_t>(data, data + size)},
              {ch.frame, demo_frame},
              {ch.frame, live_frame}});
  return 0;
}
