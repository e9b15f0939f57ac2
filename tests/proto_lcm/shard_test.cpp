/// @file Stream shards: the hash is FNV-1a 64 exactly (every process must agree on it), shards
/// cover every id once, and bad I/N texts are named.

#include "proto_lcm/shard.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace uvd::proto {
namespace {

// The published FNV-1a 64 test vectors (Fowler, Noll, Vo: the FNV reference test suite).
TEST(Shard, HashIsFnv1a64) {
  EXPECT_EQ(stable_hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(stable_hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(stable_hash("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(stable_hash("bar", stable_hash("foo")), 0x85944171f73967e8ull);  // in pieces
}

TEST(Shard, EveryStreamHasExactlyOneShard) {
  for (int count : {1, 2, 3, 7}) {
    std::vector<int> per_shard(static_cast<std::size_t>(count));
    for (int s = 0; s < 1000; ++s) {
      const std::string stream = "cam" + std::to_string(s);
      int owners = 0;
      for (int i = 0; i < count; ++i) owners += serves({i, count}, stream) ? 1 : 0;
      ASSERT_EQ(owners, 1) << stream << " of " << count;
      ++per_shard[static_cast<std::size_t>(shard_of(stream, count))];
    }
    for (int n : per_shard) EXPECT_GT(n, 1000 / count / 2) << "shards of " << count;
  }
}

TEST(Shard, ParsesIOfN) {
  const Shard shard = parse_shard("1/2");
  EXPECT_EQ(shard.index, 1);
  EXPECT_EQ(shard.count, 2);
  EXPECT_EQ(format_shard(shard), "1/2");
  const auto error = [](const std::string& text) {
    try {
      parse_shard(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("2/2").find("I = 2 is not in 0 .. 1"), std::string::npos) << error("2/2");
  EXPECT_NE(error("0/0").find("N = 0 is not in 1 .. 1024"), std::string::npos);
  EXPECT_NE(error("1").find("is not I/N"), std::string::npos);
  EXPECT_NE(error("a/2").find("is not I/N"), std::string::npos);
  EXPECT_NE(error("-1/2").find("is not I/N"), std::string::npos);
  EXPECT_NE(error("0/2x").find("is not I/N"), std::string::npos);
}

}  // namespace
}  // namespace uvd::proto
