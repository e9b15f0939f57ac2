#pragma once
/// @file Raw LCM bytes for tests that send what no generated encode() would: a message's
/// encoding, and a big-endian int32 written over one of its length fields.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace uvd::proto::testing {

/// The LCM encoding of `m` (fingerprint first), as a bus sends it.
template <typename Message>
std::vector<std::uint8_t> encoded(const Message& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

/// Writes `value` big-endian (LCM's order) at byte `at`; throws std::out_of_range past the end.
inline void put_int32(std::vector<std::uint8_t>& bytes, std::size_t at, std::int32_t value) {
  if (at + 4 > bytes.size()) throw std::out_of_range("put_int32: past the end");
  const auto v = static_cast<std::uint32_t>(value);
  const std::uint8_t big_endian[4] = {
      static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16),
      static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
  std::copy(big_endian, big_endian + 4, bytes.begin() + static_cast<std::ptrdiff_t>(at));
}

/// Raw bytes in the shape of an lcm-gen message, so that Bus::publish() sends them unchanged
/// (what a hostile or broken sender would publish).
struct RawBytes {
  const std::vector<std::uint8_t>& bytes;
  std::int64_t getEncodedSize() const { return static_cast<std::int64_t>(bytes.size()); }
  int encode(void* buffer, int offset, int) const {
    if (!bytes.empty())
      std::memcpy(static_cast<char*>(buffer) + offset, bytes.data(), bytes.size());
    return static_cast<int>(bytes.size());
  }
};

}  // namespace uvd::proto::testing
