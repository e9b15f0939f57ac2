/// @file read_image_file().

#include "daemon/encode/image_file.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <vector>

namespace uvd::encode {

cv::Mat read_image_file(const std::string& path, const proto::DecodeLimits& limits) {
  using proto::DecodeError;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DecodeError(fmt::format("{}: cannot open file", path));
  in.seekg(0, std::ios::end);
  const auto length = static_cast<std::size_t>(in.tellg());
  if (length > limits.max_bytes)
    throw DecodeError(
        fmt::format("{}: {} bytes exceeds the cap of {} bytes", path, length, limits.max_bytes));
  in.seekg(0);
  std::vector<std::uint8_t> bytes(length);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(length));
  if (!in) throw DecodeError(fmt::format("{}: read error", path));
  if (length == 0) throw DecodeError(fmt::format("{}: empty file", path));
  const auto format = proto::compressed_format_of(bytes.data(), bytes.size());
  if (!format) throw DecodeError(fmt::format("{}: not a JPEG or PNG file", path));
  try {
    return proto::decode_image(*format, 0, 0, 0, bytes.data(), bytes.size(), limits);
  } catch (const DecodeError& e) {
    throw DecodeError(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace uvd::encode
