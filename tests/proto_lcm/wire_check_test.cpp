/// @file Wire checks: valid encodings pass, every truncation and every oversized count fails
/// naming its field.

#include "proto_lcm/wire_check.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

#include "bot_core/image_t.hpp"
#include "tests/proto_lcm/wire_bytes.h"
#include "uvd/control_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/task_t.hpp"

namespace uvd::proto {
namespace {

using testing::encoded;
using testing::put_int32;

uvd::image_data_t image(int bytes) {
  uvd::image_data_t i{};
  i.encoding = uvd::image_data_t::ENCODING_JPEG;
  i.data.assign(static_cast<std::size_t>(bytes), 7);
  i.size = bytes;
  return i;
}

// Every prefix of a valid encoding is refused (each field is required), the whole passes.
template <typename Check>
void expect_only_whole_passes(const std::vector<std::uint8_t>& bytes, Check check) {
  EXPECT_EQ(check(bytes.data(), bytes.size()), std::nullopt);
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_NE(check(bytes.data(), n), std::nullopt) << "prefix of " << n << " bytes passed";
}

TEST(WireCheck, FrameImageSizeBeyondTheMessageIsNamed) {
  uvd::frame_t f{};
  f.stream = "cam";
  f.episode = "e";
  f.image = image(10000);
  std::vector<std::uint8_t> bytes = encoded(f);
  expect_only_whole_passes(bytes, frame_wire_problem);
  // image is the last field: its size sits just before the 10,000 bytes.
  put_int32(bytes, bytes.size() - 10000 - 4, 2147483647);
  const WireProblem problem = frame_wire_problem(bytes.data(), bytes.size());
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("image.size: declares 2147483647"), std::string::npos) << *problem;
  put_int32(bytes, bytes.size() - 10000 - 4, -1);
  EXPECT_NE(frame_wire_problem(bytes.data(), bytes.size())->find("negative"), std::string::npos);
}

TEST(WireCheck, FrameEmbeddingDimBeyondTheMessageIsNamed) {
  uvd::frame_embedding_t f{};
  f.stream = "cam";
  f.episode = "e";
  f.encoder = "sender:vit";
  f.dim = 1000;
  f.values.assign(1000, 0.5f);
  std::vector<std::uint8_t> bytes = encoded(f);
  expect_only_whole_passes(bytes, frame_embedding_wire_problem);
  put_int32(bytes, bytes.size() - 4000 - 4, 20000000);
  const WireProblem problem = frame_embedding_wire_problem(bytes.data(), bytes.size());
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("dim: declares 20000000"), std::string::npos) << *problem;
}

TEST(WireCheck, ControlImageCountAndSizesAreChecked) {
  uvd::control_t c{};
  c.stream = "cam";
  c.command = uvd::control_t::COMMAND_SET_TASK;
  std::vector<std::uint8_t> empty = encoded(c);
  expect_only_whole_passes(empty, control_wire_problem);
  put_int32(empty, empty.size() - 4, 20'000'000);  // num_subgoal_images is the last field
  const WireProblem problem = control_wire_problem(empty.data(), empty.size());
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("num_subgoal_images: declares 20000000"), std::string::npos) << *problem;

  c.subgoal_images = {image(30), image(40)};
  c.num_subgoal_images = 2;
  std::vector<std::uint8_t> two = encoded(c);
  expect_only_whole_passes(two, control_wire_problem);
  put_int32(two, two.size() - 40 - 4, 41);  // the second image's size
  const WireProblem second = control_wire_problem(two.data(), two.size());
  ASSERT_TRUE(second);
  EXPECT_NE(second->find("subgoal_images[1].size"), std::string::npos) << *second;
}

TEST(WireCheck, BotCoreSizeAndMetadataAreChecked) {
  bot_core::image_t img{};
  img.data.assign(500, 1);
  img.size = 500;
  bot_core::image_metadata_t meta{};
  meta.key = "exposure";
  meta.value = {1, 2, 3};
  meta.n = 3;
  img.metadata = {meta};
  img.nmetadata = 1;
  std::vector<std::uint8_t> bytes = encoded(img);
  expect_only_whole_passes(bytes, bot_core_image_wire_problem);

  std::vector<std::uint8_t> big = bytes;
  put_int32(big, 8 + 8 + 4 * 4, 2147483647);  // size follows utime and four int32 fields
  ASSERT_TRUE(bot_core_image_wire_problem(big.data(), big.size()));
  EXPECT_NE(bot_core_image_wire_problem(big.data(), big.size())->find("size: declares"),
            std::string::npos);

  std::vector<std::uint8_t> many = bytes;
  put_int32(many, 8 + 8 + 4 * 5 + 500, 20'000'000);  // nmetadata follows the pixels
  const WireProblem problem = bot_core_image_wire_problem(many.data(), many.size());
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("nmetadata: declares 20000000"), std::string::npos) << *problem;

  std::vector<std::uint8_t> value = bytes;
  put_int32(value, value.size() - 3 - 4, 4);  // metadata[0].n
  const WireProblem value_problem = bot_core_image_wire_problem(value.data(), value.size());
  ASSERT_TRUE(value_problem);
  EXPECT_NE(value_problem->find("metadata[0].n"), std::string::npos) << *value_problem;
}

TEST(WireCheck, TaskFileCountsAndStringsAreChecked) {
  uvd::task_t t{};
  t.id = "t";
  t.encoder = "e";
  t.num_frames = 2;
  t.dim = 3;
  t.embeddings = {{1, 2, 3}, {4, 5, 6}};
  t.frame_indices = {0, 1};
  t.labels = {0, 0};
  t.num_subgoals = 1;
  t.subgoals = {1};
  t.budgets = {2};
  t.thumbnails = {image(5)};
  t.num_missing = 1;
  t.missing_frames = {9};
  const std::vector<std::uint8_t> bytes = encoded(t);
  expect_only_whole_passes(bytes, task_wire_problem);
  // fingerprint, created_utime, id and encoder (length + "t\0"), then 17 bytes of scalars.
  constexpr std::size_t kId = 8 + 8, kNumFrames = kId + 6 + 6 + 17, kDim = kNumFrames + 4;
  const std::size_t num_missing = bytes.size() - 8;
  const std::size_t thumbnail_size = num_missing - 5 - 4;
  const std::pair<std::size_t, std::int32_t> lies[] = {
      {kId, 0},   {kNumFrames, 2147483647}, {kNumFrames, -2},   {kDim, 2147483647},
      {kDim, -1}, {thumbnail_size, 14},     {num_missing, 1000}};
  const char* named[] = {"id: string length 0",        "num_frames: declares 2147483647",
                         "num_frames: -2 is negative", "embeddings: the message ends",
                         "dim: -1 is negative",        "thumbnails[0].size",
                         "num_missing: declares 1000"};
  for (std::size_t k = 0; k < std::size(lies); ++k) {
    std::vector<std::uint8_t> lie = bytes;
    put_int32(lie, lies[k].first, lies[k].second);
    const WireProblem problem = task_wire_problem(lie.data(), lie.size());
    ASSERT_TRUE(problem) << named[k];
    EXPECT_NE(problem->find(named[k]), std::string::npos) << *problem;
  }
}

}  // namespace
}  // namespace uvd::proto
