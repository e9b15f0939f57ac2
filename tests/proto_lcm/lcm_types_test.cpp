/// @file The generated message types: bot_core.image_t is wire-compatible with what robot
/// stacks publish, and uvd types round-trip.

#include <gtest/gtest.h>

#include <cstdint>

#include "bot_core/image_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/subgoals_t.hpp"

namespace {

std::uint64_t rotate_left_1(std::uint64_t v) { return (v << 1) + (v >> 63); }

TEST(LcmTypes, BotCoreImageFingerprintMatchesThePublishedDefinition) {
  // Base hashes as generated from libbot's bot_core_lcmtypes (public generated code of
  // bot_core.image_metadata_t and bot_core.image_t); the fingerprint of a type is its base hash
  // plus its members' recursive hashes, rotated left by one bit.
  constexpr std::uint64_t kMetadataBase = 0x4d25b1a682bbfdc7ULL;
  constexpr std::uint64_t kImageBase = 0x6fee6cb20472ff6aULL;
  const std::uint64_t metadata = rotate_left_1(kMetadataBase);
  const std::uint64_t image = rotate_left_1(kImageBase + metadata);
  EXPECT_EQ(static_cast<std::uint64_t>(bot_core::image_metadata_t::getHash()), metadata);
  EXPECT_EQ(static_cast<std::uint64_t>(bot_core::image_t::getHash()), image);
  EXPECT_STREQ(bot_core::image_t::getTypeName(), "image_t");
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_MJPEG, 1196444237);
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_RGB, 859981650);
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_BGR, 861030210);
  EXPECT_EQ(bot_core::image_t::PIXEL_FORMAT_GRAY, 1497715271);
}

TEST(LcmTypes, BotCoreImageWireLayoutIsFieldByField) {
  bot_core::image_t image{};
  image.utime = 0x0102030405060708LL;
  image.width = 2;
  image.height = 1;
  image.row_stride = 6;
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
  image.size = 6;
  image.data = {1, 2, 3, 4, 5, 6};
  image.nmetadata = 1;
  image.metadata.resize(1);
  image.metadata[0].key = "k";
  image.metadata[0].n = 1;
  image.metadata[0].value = {9};
  std::vector<std::uint8_t> bytes(image.getEncodedSize());
  ASSERT_EQ(image.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  // 8 fingerprint + 8 utime + 5 * 4 ints + 6 data + 4 nmetadata + (4 + 2 "k\0") + 4 + 1
  EXPECT_EQ(bytes.size(), 8u + 8 + 20 + 6 + 4 + 6 + 4 + 1);
  EXPECT_EQ(bytes[8], 0x01);   // big-endian utime
  EXPECT_EQ(bytes[15], 0x08);
  EXPECT_EQ(bytes[16 + 20], 1);  // first data byte after the five int32 fields
  bot_core::image_t back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(back.data, image.data);
  EXPECT_EQ(back.metadata[0].key, "k");
}

TEST(LcmTypes, UvdMessagesRoundTrip) {
  uvd::subgoals_t s{};
  s.stream = "cam";
  s.episode = "ep";
  s.is_final = true;
  s.dim = 2;
  s.num_subgoals = 2;
  s.subgoals = {4, 9};
  s.subgoal_frames = {4, 9};
  s.budgets = {5, 5};
  s.embeddings = {{1.f, 2.f}, {3.f, 4.f}};
  s.thumbnails.assign(2, uvd::image_data_t{});
  s.num_missing = 1;
  s.missing_frames = {7};
  std::vector<std::uint8_t> bytes(s.getEncodedSize());
  s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  uvd::subgoals_t back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(back.embeddings, s.embeddings);
  EXPECT_EQ(back.missing_frames, s.missing_frames);
  // A frame_t does not decode as a subgoals_t: the fingerprint protects every channel.
  uvd::frame_t f{};
  std::vector<std::uint8_t> frame_bytes(f.getEncodedSize());
  f.encode(frame_bytes.data(), 0, static_cast<int>(frame_bytes.size()));
  EXPECT_LT(back.decode(frame_bytes.data(), 0, static_cast<int>(frame_bytes.size())), 0);
}

}  // namespace
