#pragma once
/// @file The input format of the client_outputs fuzz target, shared with the seed corpus: a
/// sequence of records, each one message published on one of uvdd's output channels, so that
/// an input can hold the pages of a list, repeats and mixtures.
///
/// A record is a channel byte (its value modulo the number of output channels picks one, in
/// the order of kOutputChannels), a big-endian 16-bit length and that many bytes (fewer if the
/// input ends first).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "proto_lcm/channels.h"

namespace uvd::fuzz {

/// uvdd's output channels a client listens to, in selector order.
enum class Output : std::uint8_t {
  kGoal,
  kSubgoals,
  kError,
  kStatus,
  kTasks,
  kFollowing,
  kEmbedding,
};
inline constexpr std::size_t kNumOutputs = 7;

/// The channel of `output` in `channels`.
inline const std::string& output_channel(const proto::Channels& channels, Output output) {
  const std::array<const std::string*, kNumOutputs> all = {
      &channels.goal,  &channels.subgoals,  &channels.error,    &channels.status,
      &channels.tasks, &channels.following, &channels.embedding};
  return *all[static_cast<std::size_t>(output) % kNumOutputs];
}

/// One message of an input.
struct Record {
  Output output;
  std::vector<std::uint8_t> bytes;
};

/// The records of an input.
inline std::vector<Record> parse_records(const std::uint8_t* data, std::size_t size) {
  std::vector<Record> records;
  std::size_t at = 0;
  while (at + 3 <= size) {
    const auto output = static_cast<Output>(data[at] % kNumOutputs);
    const std::size_t length = static_cast<std::size_t>(data[at + 1]) << 8 | data[at + 2];
    at += 3;
    const std::size_t n = std::min(length, size - at);
    records.push_back({output, std::vector<std::uint8_t>(data + at, data + at + n)});
    at += n;
  }
  return records;
}

/// An input of `records` (each at most 65,535 bytes).
inline std::vector<std::uint8_t> format_records(const std::vector<Record>& records) {
  std::vector<std::uint8_t> out;
  for (const Record& r : records) {
    out.push_back(static_cast<std::uint8_t>(r.output));
    out.push_back(static_cast<std::uint8_t>(r.bytes.size() >> 8));
    out.push_back(static_cast<std::uint8_t>(r.bytes.size()));
    out.insert(out.end(), r.bytes.begin(), r.bytes.end());
  }
  return out;
}

}  // namespace uvd::fuzz
