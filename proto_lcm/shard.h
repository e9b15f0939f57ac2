#pragma once
/// @file Which daemon of a fleet serves a stream: `uvdd --shard I/N` serves the stream ids
/// whose stable hash is I modulo N. Part of the wire contract, so that every process (and
/// every version) agrees where a stream goes.

#include <cstdint>
#include <string>
#include <string_view>

namespace uvd::proto {

/// One share of a set split N ways, shard `index` of `count` (0 <= index < count): a daemon's
/// share of the stream ids, or (`uvd batch`) a run's share of a manifest.
struct Shard {
  int index = 0;
  int count = 1;  ///< 1: every stream id
};

/// Largest number of shards.
inline constexpr int kMaxShards = 1024;

/// FNV-1a's 64-bit offset basis: stable_hash's start.
inline constexpr std::uint64_t kStableHashBasis = 14695981039346656037ull;

/// The 64-bit FNV-1a hash of the bytes of `text` (offset basis kStableHashBasis, prime
/// 1099511628211): fixed by its definition, the same on every host, compiler and run. Pass the
/// hash of what came before as `hash` to hash several pieces as one.
std::uint64_t stable_hash(std::string_view text, std::uint64_t hash = kStableHashBasis);

/// The shard, of `count`, that serves stream id `stream`.
int shard_of(std::string_view stream, int count);

/// True if `shard` serves `stream`.
inline bool serves(const Shard& shard, std::string_view stream) {
  return shard.count == 1 || shard_of(stream, shard.count) == shard.index;
}

/// Parses "I/N" (e.g. "0/2"); throws std::invalid_argument saying what is wrong.
Shard parse_shard(const std::string& text);

/// "I/N".
std::string format_shard(const Shard& shard);

}  // namespace uvd::proto
