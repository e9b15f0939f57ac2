/// @file Writes the parity image set (and optionally the scene video) for the Python tests.
/// Usage: make_test_media IMAGE_DIR [VIDEO_PATH]

#include <iostream>

#include "daemon/options/last_resort.h"
#include "tests/fixtures/test_media.h"

namespace {

// The program; main() adds the last-resort handler.
int run(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: make_test_media IMAGE_DIR [VIDEO_PATH]\n";
    return 2;
  }
  const auto paths = uvd::encode::testing::write_parity_images(argv[1]);
  std::cout << "wrote " << paths.size() << " images to " << argv[1] << "\n";
  if (argc > 2) {
    if (!uvd::encode::testing::write_scene_video(argv[2], 40, 640, 480, 30.0)) {
      std::cerr << "cannot write " << argv[2] << "\n";
      return 1;
    }
    std::cout << "wrote " << argv[2] << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return uvd::options::run_main("make_test_media", [&] { return run(argc, argv); });
}
