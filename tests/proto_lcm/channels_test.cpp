/// @file Channels: every channel of a deployment is its prefix plus a fixed, distinct suffix.

#include "proto_lcm/channels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace uvd::proto {
namespace {

std::vector<std::string> all(const Channels& c) {
  return {c.frame, c.frame_embedding, c.control,   c.embedding,   c.subgoals, c.goal,  c.status,
          c.error, c.tasks,           c.following, c.observation, c.state,    c.action};
}

TEST(Channels, DefaultPrefixGivesTheDocumentedNames) {
  const Channels c;
  EXPECT_EQ(all(c), (std::vector<std::string>{
                        "UVD_FRAME", "UVD_FRAME_EMBEDDING", "UVD_CONTROL", "UVD_EMBEDDING",
                        "UVD_SUBGOALS", "UVD_GOAL", "UVD_STATUS", "UVD_ERROR", "UVD_TASKS",
                        "UVD_FOLLOWING", "UVD_SIM_OBS", "UVD_SIM_STATE", "UVD_SIM_ACTION"}));
}

TEST(Channels, EveryChannelCarriesThePrefix) {
  const Channels c("LAB2.arm+");
  const Channels default_prefix;
  const std::vector<std::string> with = all(c), without = all(default_prefix);
  for (std::size_t i = 0; i < with.size(); ++i)
    EXPECT_EQ(with[i], "LAB2.arm+" + without[i].substr(std::string(kDefaultPrefix).size()));
  EXPECT_EQ(std::set<std::string>(with.begin(), with.end()).size(), with.size());
  EXPECT_EQ(Channels("").frame, "FRAME");
}

// The longest prefix still gives channels LCM takes, and its longest channel is LCM's limit.
TEST(Channels, TheLongestPrefixGivesChannelsLcmTakes) {
  std::size_t longest = 0;
  for (const std::string& channel : all(Channels(std::string(kMaxPrefixLength, 'P'))))
    longest = std::max(longest, channel.size());
  EXPECT_EQ(longest, kMaxChannelLength);
}

}  // namespace
}  // namespace uvd::proto
