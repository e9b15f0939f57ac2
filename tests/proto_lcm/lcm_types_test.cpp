/// @file The generated message types: bot_core.image_t is wire-compatible with what robot
/// stacks publish, and every uvd and bot_core type round-trips.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "bot_core/image_t.hpp"
#include "uvd/control_t.hpp"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/image_data_t.hpp"
#include "uvd/reward_t.hpp"
#include "uvd/sim_action_t.hpp"
#include "uvd/sim_observation_t.hpp"
#include "uvd/sim_state_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/stream_status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_info_t.hpp"
#include "uvd/task_list_t.hpp"
#include "uvd/task_t.hpp"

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
  EXPECT_EQ(bytes[8], 0x01);  // big-endian utime
  EXPECT_EQ(bytes[15], 0x08);
  EXPECT_EQ(bytes[16 + 20], 1);  // first data byte after the five int32 fields
  bot_core::image_t back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(back.data, image.data);
  EXPECT_EQ(back.metadata[0].key, "k");
}

// Encodes `message`, decodes the bytes into a fresh message and encodes that again: the two
// encodings must be identical, so a field that decode() drops, misreads or reorders shows up
// (every message below sets every field to a value other than its default). A truncated
// encoding must not decode.
template <typename Message>
void expect_round_trip(const Message& message) {
  std::vector<std::uint8_t> bytes(message.getEncodedSize());
  ASSERT_EQ(message.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  Message back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  std::vector<std::uint8_t> again(back.getEncodedSize());
  ASSERT_EQ(back.encode(again.data(), 0, static_cast<int>(again.size())),
            static_cast<int>(again.size()));
  EXPECT_EQ(again, bytes) << Message::getTypeName() << " does not survive encode/decode";
  Message truncated;
  EXPECT_LT(truncated.decode(bytes.data(), 0, static_cast<int>(bytes.size()) - 1), 0)
      << Message::getTypeName();
}

uvd::image_data_t image_data(std::int8_t encoding, std::uint8_t first) {
  uvd::image_data_t i{};
  i.encoding = encoding;
  i.width = 3;
  i.height = 2;
  i.row_stride = 9;
  i.data = {first, 2, 3, 250};
  i.size = static_cast<int>(i.data.size());
  return i;
}

uvd::reward_t reward() {
  uvd::reward_t r{};
  r.progress = 0.25;
  r.subgoal_bonus = 3;
  r.final_bonus = 6;
  r.total = 9.25;
  r.normalized_distance = 0.125;
  r.final_normalized_distance = 0.75;
  return r;
}

uvd::stream_status_t stream_status() {
  uvd::stream_status_t s{};
  s.stream = "cam0";
  s.role = uvd::frame_t::ROLE_LIVE;
  s.episode = "rollout-1";
  s.task_id = "task-1";
  s.received = 100;
  s.decoded = 99;
  s.rejected = 1;
  s.dropped = 2;
  s.queue_depth = 3;
  s.fps = 29.5;
  s.latency_p50_ms = 1.5;
  s.latency_p99_ms = 6.25;
  s.goal_index = 1;
  s.num_goals = 4;
  s.normalized_distance = 0.5;
  s.reward = -0.5;
  return s;
}

uvd::task_info_t task_info() {
  uvd::task_info_t t{};
  t.id = "task-1";
  t.encoder = "0123456789abcdef";
  t.dim = 8;
  t.num_frames = 120;
  t.created_utime = 1700000000000000;
  t.subgoals = {30, 119};
  t.budgets = {31, 89};
  t.num_subgoals = 2;
  return t;
}

TEST(LcmTypes, EveryUvdMessageRoundTrips) {
  std::set<std::string> covered;
  const auto check = [&covered](const auto& message) {
    expect_round_trip(message);
    covered.insert(message.getTypeName());
  };

  const uvd::image_data_t jpeg = image_data(uvd::image_data_t::ENCODING_JPEG, 1);
  const uvd::image_data_t png = image_data(uvd::image_data_t::ENCODING_PNG, 7);
  check(jpeg);
  check(reward());
  check(stream_status());
  check(task_info());

  uvd::control_t c{};
  c.utime = 1234567890123;
  c.stream = "cam0";
  c.command = uvd::control_t::COMMAND_SET_TASK;
  c.episode = "ep-1";
  c.num_frames = 42;
  c.task_id = "task-7";
  c.goal_mode = uvd::control_t::GOAL_MODE_NEAREST;
  c.reward_mode = uvd::control_t::REWARD_MODE_FINAL_GOAL;
  c.subgoal_images = {jpeg, png};
  c.num_subgoal_images = 2;
  check(c);

  uvd::embedding_t e{};
  e.utime = 11;
  e.frame_utime = 10;
  e.stream = "cam0";
  e.episode = "ep-1";
  e.frame_index = 5;
  e.encoder = "pixel";
  e.values = {0.5f, -1.25f, 3e6f};
  e.dim = 3;
  check(e);

  uvd::frame_embedding_t fe{};
  fe.utime = 13;
  fe.stream = "cam0";
  fe.episode = "ep-1";
  fe.frame_index = 6;
  fe.role = uvd::frame_t::ROLE_LIVE;
  fe.encoder_name = "dinov2-vitl14";
  fe.encoder = "torchscript:dinov2:0123";
  fe.values = {0.25f, -2.0f};
  fe.dim = 2;
  check(fe);

  uvd::error_t err{};
  err.utime = 12;
  err.stream = "cam0";
  err.episode = "ep-1";
  err.frame_index = 9;
  err.channel = "UVD_FRAME";
  err.code = "bad_field";
  err.text = "role: unknown value 7";
  check(err);

  uvd::frame_t f{};
  f.utime = 13;
  f.stream = "cam0";
  f.episode = "ep-1";
  f.frame_index = 3;
  f.role = uvd::frame_t::ROLE_DEMO;
  f.image = png;
  check(f);

  uvd::goal_t g{};
  g.utime = 14;
  g.frame_utime = 13;
  g.stream = "cam0";
  g.episode = "rollout-1";
  g.frame_index = 17;
  g.task_id = "task-1";
  g.goal_mode = uvd::control_t::GOAL_MODE_BUDGETED;
  g.reward_mode = uvd::control_t::REWARD_MODE_UVD;
  g.goal_index = 1;
  g.next_goal_index = 2;
  g.num_goals = 4;
  g.goal_frame = 60;
  g.steps_on_goal = 5;
  g.distance = 12.5;
  g.normalized_distance = 0.375;
  g.switched = 1;
  g.forced = 1;
  g.done = 1;
  g.nearest_frame = 58;
  g.reward = reward();
  g.latency_us = 640;
  check(g);

  uvd::sim_action_t a{};
  a.utime = 15;
  a.stream = "sim0";
  a.episode = "rollout-2";
  a.step = 7;
  a.dx = 0.1f;
  a.dy = -0.2f;
  a.dz = 0.3f;
  a.gripper = 1.f;
  a.goal_index = 2;
  check(a);

  uvd::sim_observation_t o{};
  o.utime = 16;
  o.stream = "sim0";
  o.episode = "rollout-2";
  o.step = 7;
  o.image = jpeg;
  o.proprio = {0.5f, 0.25f};
  o.num_proprio = 2;
  check(o);

  uvd::sim_state_t ss{};
  ss.utime = 16;
  ss.stream = "sim0";
  ss.episode = "rollout-2";
  ss.step = 7;
  ss.seed = 99;
  ss.task_order = "microwave,kettle";
  ss.qpos = {0.1, 0.2, 0.3};
  ss.nq = 3;
  ss.grasped = 1;
  ss.completed = {1, 0};
  ss.num_subtasks = 2;
  check(ss);

  uvd::following_t follow{};
  follow.utime = 16;
  follow.request_utime = 15;
  follow.stream = "cam0";
  follow.task_id = "pick-1";
  follow.goal_mode = uvd::control_t::GOAL_MODE_BUDGETED;
  follow.reward_mode = uvd::control_t::REWARD_MODE_UVD;
  follow.num_goals = 4;
  check(follow);

  uvd::status_t st{};
  st.utime = 17;
  st.uptime_s = 3.5;
  st.encoder = "0123456789abcdef";
  st.dim = 8;
  st.workers = 2;
  st.num_tasks = 1;
  st.errors = 4;
  st.streams = {stream_status()};
  st.num_streams = 1;
  check(st);

  uvd::subgoals_t s{};
  s.utime = 18;
  s.stream = "cam";
  s.episode = "ep";
  s.is_final = 1;
  s.stored = 1;
  s.encoder = "0123456789abcdef";
  s.num_frames = 12;
  s.dim = 2;
  s.min_interval = 3;
  s.gamma = 0.08;
  s.window = 5;
  s.normalize = 1;
  s.subgoals = {4, 9};
  s.subgoal_frames = {4, 10};
  s.budgets = {5, 6};
  s.embeddings = {{1.f, 2.f}, {3.f, 4.f}};
  s.thumbnails = {jpeg, png};
  s.num_subgoals = 2;
  s.missing_frames = {7};
  s.num_missing = 1;
  s.num_dropped = 1;
  s.decompose_ms = 0.5;
  check(s);

  uvd::task_list_t tl{};
  tl.utime = 19;
  tl.tasks = {task_info()};
  tl.num_tasks = 1;
  check(tl);

  uvd::task_t t{};
  t.created_utime = 20;
  t.id = "task-1";
  t.encoder = "0123456789abcdef";
  t.min_interval = 3;
  t.gamma = 0.08;
  t.window = 5;
  t.normalize = 1;
  t.embeddings = {{1.f, 2.f}, {3.f, 4.f}, {5.f, 6.f}};
  t.num_frames = 3;
  t.dim = 2;
  t.frame_indices = {0, 1, 3};
  t.labels = {0, 0, 1};
  t.subgoals = {1, 2};
  t.budgets = {2, 1};
  t.thumbnails = {jpeg, png};
  t.num_subgoals = 2;
  t.missing_frames = {2};
  t.num_missing = 1;
  check(t);

  // Every type of proto_lcm/uvd is covered: a new .lcm file needs a case above.
  std::set<std::string> defined;
  for (const auto& entry : std::filesystem::directory_iterator(UVD_PROTO_LCM_DIR "/uvd")) {
    if (entry.path().extension() == ".lcm") defined.insert(entry.path().stem().string());
  }
  EXPECT_EQ(covered, defined);

  // A frame_t does not decode as a subgoals_t: the fingerprint protects every channel.
  std::vector<std::uint8_t> frame_bytes(f.getEncodedSize());
  f.encode(frame_bytes.data(), 0, static_cast<int>(frame_bytes.size()));
  uvd::subgoals_t wrong;
  EXPECT_LT(wrong.decode(frame_bytes.data(), 0, static_cast<int>(frame_bytes.size())), 0);
}

TEST(LcmTypes, BotCoreImageRoundTrips) {
  bot_core::image_metadata_t m{};
  m.key = "exposure";
  m.value = {1, 2, 3};
  m.n = 3;
  expect_round_trip(m);
  bot_core::image_t image{};
  image.utime = 21;
  image.width = 2;
  image.height = 1;
  image.row_stride = 8;
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_BGR;
  image.data = {1, 2, 3, 4, 5, 6, 0, 0};
  image.size = 8;
  image.metadata = {m, m};
  image.nmetadata = 2;
  expect_round_trip(image);
}

}  // namespace
