/// @file Wire checks: valid encodings pass, every truncation and every oversized count fails
/// naming its field.

#include "proto_lcm/wire_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "bot_core/image_t.hpp"
#include "tests/proto_lcm/wire_bytes.h"
#include "uvd/control_t.hpp"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/sim_state_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"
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

// Where the big-endian bytes of `sentinel` (a field set to it) end in `bytes`: the offset of the
// field after it. Fails the test if the sentinel is not there exactly once.
template <typename Int>
std::size_t after(const std::vector<std::uint8_t>& bytes, Int sentinel) {
  std::vector<std::uint8_t> pattern;
  for (int shift = 8 * (static_cast<int>(sizeof(Int)) - 1); shift >= 0; shift -= 8)
    pattern.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(sentinel) >> shift));
  const auto at = std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end());
  EXPECT_NE(at, bytes.end()) << "sentinel not found";
  EXPECT_EQ(std::search(at + 1, bytes.end(), pattern.begin(), pattern.end()), bytes.end())
      << "sentinel found twice";
  return static_cast<std::size_t>(at - bytes.begin()) + pattern.size();
}

// `bytes` with the int32 at `at` set to `value` fails `check`, and its problem names `named`.
template <typename Check>
void expect_lie_named(std::vector<std::uint8_t> bytes, std::size_t at, std::int32_t value,
                      Check check, const std::string& named) {
  put_int32(bytes, at, value);
  const WireProblem problem = check(bytes.data(), bytes.size());
  ASSERT_TRUE(problem) << named;
  EXPECT_NE(problem->find(named), std::string::npos) << *problem;
}

constexpr std::int64_t kSentinel64 = 0x0102030405060708;
constexpr std::int32_t kSentinel32 = 0x7a7b7c7d;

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

// uvdd's outputs, as the clients receive them (issue 23, finding 12: 40-byte messages declaring
// 1e7-5e8 elements took `uvd monitor` to 2 GB).

TEST(WireCheck, StatusStreamCountAndStringsAreChecked) {
  uvd::status_t s{};
  s.daemon_id = "host:1";
  s.encoder = "pixel";
  s.errors = kSentinel64;
  uvd::stream_status_t st{};
  st.stream = "cam0";
  st.episode = "e";
  st.task_id = "t";
  s.streams = {st, st};
  s.num_streams = 2;
  const std::vector<std::uint8_t> bytes = encoded(s);
  expect_only_whole_passes(bytes, status_wire_problem);
  const std::size_t num_streams = after(bytes, kSentinel64);
  expect_lie_named(bytes, num_streams, 10'000'000, status_wire_problem,
                   "num_streams: declares 10000000 element(s)");
  expect_lie_named(bytes, num_streams, -1, status_wire_problem, "num_streams: -1 is negative");
  expect_lie_named(bytes, num_streams + 4, 1'000'000, status_wire_problem,
                   "streams[0].stream: the message ends");
}

TEST(WireCheck, SubgoalsCountsDimAndThumbnailsAreChecked) {
  uvd::subgoals_t s{};
  s.stream = "cam0";
  s.episode = "t";
  s.encoder = "pixel";
  s.num_frames = kSentinel32;
  s.dim = 3;
  s.total_missing = kSentinel32 + 1;
  s.num_subgoals = 2;
  s.subgoals = {1, 2};
  s.subgoal_frames = {1, 2};
  s.budgets = {2, 1};
  s.embeddings = {{1, 2, 3}, {4, 5, 6}};
  s.thumbnails = {image(5), image(6)};
  s.num_missing = 1;
  s.missing_frames = {kSentinel32 + 2};
  const std::vector<std::uint8_t> bytes = encoded(s);
  expect_only_whole_passes(bytes, subgoals_wire_problem);
  const std::size_t num_subgoals = after(bytes, kSentinel32 + 1);
  expect_lie_named(bytes, num_subgoals, 500'000'000, subgoals_wire_problem,
                   "num_subgoals: declares 500000000 element(s)");
  const std::size_t dim = after(bytes, kSentinel32);
  expect_lie_named(bytes, dim, 500'000'000, subgoals_wire_problem, "embeddings: the message ends");
  expect_lie_named(bytes, dim, -3, subgoals_wire_problem, "dim: -3 is negative");
  const std::size_t num_missing = after(bytes, kSentinel32 + 2) - 8;
  expect_lie_named(bytes, num_missing, 100'000'000, subgoals_wire_problem,
                   "num_missing: declares 100000000");
  // The second thumbnail's size sits before its 6 bytes, then num_missing.
  expect_lie_named(bytes, num_missing - 6 - 4, 1000, subgoals_wire_problem, "thumbnails[1].size");
}

TEST(WireCheck, TaskListCountsAreChecked) {
  uvd::task_list_t l{};
  l.total_tasks = kSentinel32;
  uvd::task_info_t t{};
  t.id = "t";
  t.encoder = "pixel";
  t.created_utime = kSentinel64;
  t.num_subgoals = 2;
  t.subgoals = {3, 7};
  t.budgets = {4, 4};
  l.tasks = {t};
  l.num_tasks = 1;
  const std::vector<std::uint8_t> bytes = encoded(l);
  expect_only_whole_passes(bytes, task_list_wire_problem);
  expect_lie_named(bytes, after(bytes, kSentinel32), 10'000'000, task_list_wire_problem,
                   "num_tasks: declares 10000000 element(s)");
  expect_lie_named(bytes, after(bytes, kSentinel64), 300'000'000, task_list_wire_problem,
                   "tasks[0].num_subgoals: declares 300000000");
}

TEST(WireCheck, EmbeddingDimIsChecked) {
  uvd::embedding_t e{};
  e.stream = "cam0";
  e.frame_index = kSentinel32;
  e.dim = 4;
  e.values = {1, 2, 3, 4};
  const std::vector<std::uint8_t> bytes = encoded(e);
  expect_only_whole_passes(bytes, embedding_wire_problem);
  // After frame_index: the encoder, an empty string (its length and the NUL), then dim.
  expect_lie_named(bytes, after(bytes, kSentinel32) + 5, 500'000'000, embedding_wire_problem,
                   "dim: declares 500000000");
}

TEST(WireCheck, SimulatorArraysAreChecked) {
  uvd::sim_observation_t o{};
  o.stream = "sim";
  o.image = image(20);
  o.num_proprio = 3;
  o.proprio = {1, 2, 3};
  const std::vector<std::uint8_t> observation = encoded(o);
  expect_only_whole_passes(observation, sim_observation_wire_problem);
  expect_lie_named(observation, observation.size() - 3 * 4 - 4, 400'000'000,
                   sim_observation_wire_problem, "num_proprio: declares 400000000");
  expect_lie_named(observation, observation.size() - 3 * 4 - 4 - 20 - 4, 2147483647,
                   sim_observation_wire_problem, "image.size: declares 2147483647");

  uvd::sim_state_t s{};
  s.stream = "sim";
  s.seed = kSentinel64;
  s.nq = 2;
  s.qpos = {0.5, 0.25};
  s.num_subtasks = 3;
  s.completed = {1, 0, 1};
  const std::vector<std::uint8_t> state = encoded(s);
  expect_only_whole_passes(state, sim_state_wire_problem);
  // After seed: task_order, an empty string (5 bytes), then nq.
  expect_lie_named(state, after(state, kSentinel64) + 5, 300'000'000, sim_state_wire_problem,
                   "nq: declares 300000000");
  expect_lie_named(state, state.size() - 3 - 4, 500'000'000, sim_state_wire_problem,
                   "num_subtasks: declares 500000000");

  uvd::sim_action_t a{};
  a.stream = "sim";
  const std::vector<std::uint8_t> action = encoded(a);
  expect_only_whole_passes(action, sim_action_wire_problem);
  expect_lie_named(action, 8 + 8, 1'000'000, sim_action_wire_problem, "stream: the message ends");
}

// The types without arrays still have their strings checked (a length of 0 or beyond the
// message).
TEST(WireCheck, StringsOfGoalErrorAndFollowingAreChecked) {
  uvd::goal_t g{};
  g.stream = "cam0";
  g.task_id = "t";
  const std::vector<std::uint8_t> goal = encoded(g);
  expect_only_whole_passes(goal, goal_wire_problem);
  expect_lie_named(goal, 8 + 16, 0, goal_wire_problem, "stream: string length 0");

  uvd::error_t e{};
  e.code = "bad_field";
  e.text = "frame_index: negative";
  const std::vector<std::uint8_t> error = encoded(e);
  expect_only_whole_passes(error, error_wire_problem);
  expect_lie_named(error, 8 + 8, 1'000'000, error_wire_problem, "stream: the message ends");

  uvd::following_t f{};
  f.stream = "cam0";
  f.task_id = "t";
  const std::vector<std::uint8_t> following = encoded(f);
  expect_only_whole_passes(following, following_wire_problem);
  expect_lie_named(following, 8 + 16, -7, following_wire_problem, "stream: string length -7");
}

}  // namespace
}  // namespace uvd::proto
