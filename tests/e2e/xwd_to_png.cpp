/// @file Converts an Xvfb frame buffer (XWD, from `Xvfb -fbdir`) to PNG, for screenshots of
/// lcm-spy in the tests. Usage: xwd_to_png XWD_FILE PNG_FILE

#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "daemon/options/last_resort.h"

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

int shift_of(std::uint32_t mask) {
  int s = 0;
  while (mask != 0 && (mask & 1u) == 0) {
    mask >>= 1;
    ++s;
  }
  return s;
}

// The program; main() adds the last-resort handler.
int run(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: xwd_to_png XWD_FILE PNG_FILE\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<std::uint8_t> f((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
  if (f.size() < 100) {
    std::cerr << argv[1] << ": not an XWD file\n";
    return 1;
  }
  // XWDFileHeader: 25 big-endian 32-bit fields.
  const std::uint32_t header_size = be32(&f[0]), width = be32(&f[16]), height = be32(&f[20]);
  const std::uint32_t byte_order = be32(&f[28]), bits_per_pixel = be32(&f[44]);
  const std::uint32_t bytes_per_line = be32(&f[48]);
  const std::uint32_t red_mask = be32(&f[56]), green_mask = be32(&f[60]), blue_mask = be32(&f[64]);
  const std::uint32_t ncolors = be32(&f[76]);
  const std::size_t offset = header_size + 12u * ncolors;
  if (bits_per_pixel != 32 || offset + std::size_t{bytes_per_line} * height > f.size()) {
    std::cerr << argv[1] << ": unsupported XWD (" << bits_per_pixel << " bits per pixel)\n";
    return 1;
  }
  cv::Mat bgr(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const std::uint8_t* p = &f[offset + y * bytes_per_line + x * 4];
      const std::uint32_t v = byte_order == 0
                                  ? (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) |
                                        (std::uint32_t{p[1]} << 8) | p[0]
                                  : be32(p);
      bgr.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>((v & blue_mask) >> shift_of(blue_mask)),
                    static_cast<std::uint8_t>((v & green_mask) >> shift_of(green_mask)),
                    static_cast<std::uint8_t>((v & red_mask) >> shift_of(red_mask)));
    }
  }
  return cv::imwrite(argv[2], bgr) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return uvd::options::run_main("xwd_to_png", [&] { return run(argc, argv); });
}
