/// @file Stream shards.

#include "proto_lcm/shard.h"

#include <fmt/format.h>

#include <charconv>
#include <stdexcept>

namespace uvd::proto {

std::uint64_t stable_hash(std::string_view text, std::uint64_t hash) {
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

int shard_of(std::string_view stream, int count) {
  return static_cast<int>(stable_hash(stream) % static_cast<std::uint64_t>(count));
}

namespace {

// The whole of `text` as a non-negative decimal number, or -1.
int whole_number(std::string_view text) {
  int value = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty() ? value : -1;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const int index =
      slash == std::string::npos ? -1 : whole_number(std::string_view(text).substr(0, slash));
  const int count =
      slash == std::string::npos ? -1 : whole_number(std::string_view(text).substr(slash + 1));
  if (index < 0 || count < 0)
    throw std::invalid_argument(
        fmt::format("'{}' is not I/N (shard I of N, e.g. 0/2 and 1/2)", text));
  if (count < 1 || count > kMaxShards)
    throw std::invalid_argument(
        fmt::format("'{}': N = {} is not in 1 .. {}", text, count, kMaxShards));
  if (index >= count)
    throw std::invalid_argument(fmt::format(
        "'{}': I = {} is not in 0 .. {} (shards are counted from 0)", text, index, count - 1));
  return {index, count};
}

std::string format_shard(const Shard& shard) {
  return fmt::format("{}/{}", shard.index, shard.count);
}

}  // namespace uvd::proto
