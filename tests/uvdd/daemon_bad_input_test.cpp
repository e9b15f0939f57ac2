/// @file Every bad input gets an error naming stream, episode, frame, code and reason, and a
/// well-behaved stream is served completely meanwhile.

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "daemon/uvdd/logging.h"
#include "proto_lcm/image_codec.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;

cv::Mat scene(int t) { return encode::testing::scene_frame(t, 30, 160, 120); }

uvd::frame_t live_frame(const std::string& stream, int index, uvd::image_data_t image) {
  uvd::frame_t f{};
  f.utime = bus::now_utime();
  f.stream = stream;
  f.episode = "e";
  f.frame_index = index;
  f.role = uvd::frame_t::ROLE_LIVE;
  f.image = std::move(image);
  return f;
}

struct BadInput {
  std::string code;     // expected error code
  std::string mention;  // expected in the text
  std::function<void(Harness&)> send;
};

TEST(DaemonBadInput, EveryBadInputGetsAnErrorAndTheGoodStreamIsServed) {
  Harness h("bad", [](Config& c) {
    c.bot_core = {"BOT_CAM=botcam"};
    c.max_pixels = 1'000'000;
  });
  // A task for the good stream.
  h.client->begin_demo("cam0", "task");
  for (int t = 0; t < 90; ++t)
    h.client->send_frame("cam0", "task", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo("cam0", "task", 90);
  ASSERT_TRUE(h.client->wait_final_subgoals("cam0", "task").stored);
  h.client->follow_task("good", "task");

  const uvd::image_data_t jpeg = proto::encode(scene(5), uvd::image_data_t::ENCODING_JPEG);
  auto with = [&](auto change) {
    uvd::image_data_t image = jpeg;
    change(image);
    image.size = static_cast<int>(image.data.size());
    return image;
  };
  const std::vector<BadInput> cases = {
      {"decode_failed", "jpeg: corrupt",
       [&](Harness& x) {
         x.client->follow_task("bad1", "task");
         x.client->send_frame(live_frame("bad1", 0, with([](auto& i) {
                                           for (std::size_t k = 200; k < i.data.size(); k += 7)
                                             i.data[k] ^= 0x5a;
                                           i.data.resize(i.data.size() / 2);
                                         })));
       }},
      {"decode_failed", "empty image data",
       [&](Harness& x) {
         x.client->send_frame(live_frame("bad2", 0, with([](auto& i) { i.data.clear(); })));
       }},
      {"decode_failed", "image.encoding: unknown value 42",
       [&](Harness& x) {
         x.client->send_frame(live_frame("bad3", 0, with([](auto& i) { i.encoding = 42; })));
       }},
      {"decode_failed", "but 1000x120 with stride",
       [&](Harness& x) {
         uvd::image_data_t raw = proto::encode(scene(1), uvd::image_data_t::ENCODING_RGB8);
         raw.width = 1000;  // declared size does not match the bytes
         x.client->send_frame(live_frame("bad4", 0, raw));
       }},
      // Over the configured --max-pixels, under the default cap: refused by the configured one.
      {"decode_failed", "2000000 pixels exceeds the cap of 1000000",
       [&](Harness& x) {
         uvd::image_data_t raw{};
         raw.encoding = uvd::image_data_t::ENCODING_MONO8;
         raw.width = 2000;
         raw.height = 1000;
         raw.data.assign(16, 0);
         raw.size = 16;
         x.client->send_frame(live_frame("bad5", 0, raw));
       }},
      {"bad_field", "role: unknown value 9",
       [&](Harness& x) {
         uvd::frame_t f = live_frame("bad6", 0, jpeg);
         f.role = 9;
         x.client->send_frame(f);
       }},
      {"bad_field", "frame_index: -4 is negative",
       [&](Harness& x) { x.client->send_frame(live_frame("bad7", -4, jpeg)); }},
      {"bad_stream", "stream",
       [&](Harness& x) { x.client->send_frame(live_frame("has space", 0, jpeg)); }},
      {"unknown_task", "nope",
       [&](Harness& x) {
         EXPECT_THROW(x.client->follow_task("bad8", "nope"), client::ClientError);
       }},
      {"no_task", "SET_TASK",
       [&](Harness& x) { x.client->send_frame(live_frame("bad9", 0, jpeg)); }},
      {"bad_task_id", "episode", [&](Harness& x) { x.client->begin_demo("bad10", "../evil"); }},
      {"task_exists", "task", [&](Harness& x) { x.client->begin_demo("bad11", "task"); }},
      {"no_demo", "BEGIN_DEMO",
       [&](Harness& x) {
         uvd::frame_t f = live_frame("bad12", 0, jpeg);
         f.role = uvd::frame_t::ROLE_DEMO;
         x.client->send_frame(f);
       }},
      {"no_demo", "no demo", [&](Harness& x) { x.client->end_demo("bad13", "never", 3); }},
      {"demo_gap", "3..5",
       [&](Harness& x) {
         x.client->begin_demo("bad14", "gappy");
         for (int t : {0, 1, 2, 6})
           x.client->send_frame("bad14", "gappy", t, client::Role::kDemo, scene(t));
       }},
      {"demo_out_of_order", "frame_index",
       [&](Harness& x) {
         x.client->begin_demo("bad15", "dup");
         for (int t : {0, 1, 1})
           x.client->send_frame("bad15", "dup", t, client::Role::kDemo, scene(t));
       }},
      {"empty_demo", "no frame",
       [&](Harness& x) {
         x.client->begin_demo("bad16", "empty");
         x.client->end_demo("bad16", "empty", 0);
       }},
      {"malformed_message", "frame_t",
       [&](Harness& x) {
         uvd::error_t not_a_frame{};
         x.bus->publish(x.client->channels().frame, not_a_frame);
       }},
      {"bad_command", "command: unknown value 77",
       [&](Harness& x) {
         uvd::control_t c{};
         c.stream = "bad17";
         c.command = 77;
         x.bus->publish(x.client->channels().control, c);
       }},
      {"bad_field", "goal_mode",
       [&](Harness& x) {
         x.client->follow_images("bad18", {scene(3)}, client::RewardMode::kDefault);
         uvd::control_t c{};
         c.stream = "bad18";
         c.command = uvd::control_t::COMMAND_SET_TASK;
         c.goal_mode = uvd::control_t::GOAL_MODE_BUDGETED;
         c.num_subgoal_images = 1;
         c.subgoal_images = {jpeg};
         x.bus->publish(x.client->channels().control, c);
       }},
      {"decode_failed", "pixelformat",
       [&](Harness& x) {
         bot_core::image_t image{};
         image.pixelformat = bot_core::image_t::PIXEL_FORMAT_BAYER_RGGB;
         image.width = 4;
         image.height = 4;
         image.data.assign(16, 0);
         image.size = 16;
         x.bus->publish("BOT_CAM", image);
       }},
      {"unknown_task", "gone", [&](Harness& x) { x.client->delete_task("gone"); }},
      {"bad_task_id", "task_id", [&](Harness& x) { x.client->delete_task("a/b"); }},
  };

  int good_frames = 0;
  int good_answers = 0;
  h.client->on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "good") ++good_answers;
  });
  for (const BadInput& bad : cases) {
    const std::size_t before = h.errors.size();
    bad.send(h);
    // The good stream keeps being answered, frame after frame, while the bad input is handled.
    for (int k = 0; k < 3; ++k) {
      h.client->send_frame("good", "g", good_frames, client::Role::kLive, scene(good_frames % 90));
      h.client->wait_goal("good", "g", good_frames);
      ++good_frames;
    }
    const uvd::error_t* found = nullptr;
    const bool answered = h.pump_until([&] {
      for (std::size_t i = before; i < h.errors.size(); ++i)
        if (h.errors[i].code == bad.code && h.errors[i].text.find(bad.mention) != std::string::npos)
          found = &h.errors[i];
      return found != nullptr;
    });
    std::string seen;
    for (std::size_t i = before; i < h.errors.size(); ++i)
      seen += "\n  " + h.errors[i].code + ": " + h.errors[i].text;
    ASSERT_TRUE(answered) << "no '" << bad.code << "' error mentioning '" << bad.mention
                          << "'; got:" << seen;
  }
  EXPECT_EQ(good_answers, good_frames);
  for (const auto& e : h.errors) EXPECT_NE(e.stream, "good") << e.code << ": " << e.text;

  // The frame-level errors carry their stream and frame.
  const uvd::error_t* neg = nullptr;
  for (const auto& e : h.errors)
    if (e.stream == "bad7") neg = &e;
  ASSERT_NE(neg, nullptr);
  EXPECT_EQ(neg->frame_index, -4);
  EXPECT_EQ(neg->episode, "e");
  EXPECT_EQ(neg->channel, h.client->channels().frame);

  // Counters in the heartbeat.
  h.daemon->publish_status();
  const uvd::status_t status = h.client->wait_status();
  const auto stream_status = [&](const std::string& name) -> const uvd::stream_status_t* {
    for (const auto& st : status.streams)
      if (st.stream == name) return &st;
    return nullptr;
  };
  const uvd::stream_status_t* good = stream_status("good");
  ASSERT_NE(good, nullptr) << "no status for the good stream";
  EXPECT_EQ(good->received, good_frames);
  EXPECT_EQ(good->rejected, 0);
  EXPECT_EQ(good->dropped, 0);
  const uvd::stream_status_t* bad1 = stream_status("bad1");
  ASSERT_NE(bad1, nullptr) << "no status for stream bad1";
  EXPECT_EQ(bad1->rejected, 1);
  EXPECT_GE(status.errors, static_cast<std::int64_t>(cases.size()));
}

// Issue 23, finding 3: episode ids of live frames were never checked. Ten frames with 3 MB
// episode ids made every heartbeat ~30 MB, and an episode "x\n<line>" forged a line in the
// log. Every id on every message now follows the task-id rules (bad_task_id, naming the field),
// the refused id is not echoed, and no log line holds a raw control character.
TEST(DaemonBadInput, IdsOnEveryMessageFollowTheTaskIdRulesAndNoLogLineIsForged) {
  std::ostringstream log;
  const auto previous = spdlog::default_logger();
  auto capture = std::make_shared<spdlog::logger>(
      "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  capture->set_formatter(log_formatter());
  spdlog::set_default_logger(capture);
  spdlog::set_level(spdlog::level::warn);
  {
    Harness h("ids");
    h.client->begin_demo("cam0", "task");
    for (int t = 0; t < 90; ++t)
      h.client->send_frame("cam0", "task", t, client::Role::kDemo, scene(t),
                           client::Encoding::kPng);
    h.client->end_demo("cam0", "task", 90);
    ASSERT_TRUE(h.client->wait_final_subgoals("cam0", "task").stored);
    h.client->follow_task("good", "task");
    h.client->follow_task("atk", "task");

    const uvd::image_data_t jpeg = proto::encode(scene(5), uvd::image_data_t::ENCODING_JPEG);
    const std::string huge(3'000'000, 'e');
    for (int i = 0; i < 10; ++i) {
      uvd::frame_t f = live_frame("atk", i, jpeg);
      f.episode = huge;
      h.client->send_frame(f);
    }
    uvd::frame_t forged = live_frame("atk2", 0, jpeg);
    forged.episode = "x\n2026-01-01T00:00:00.000 info forged line";
    h.client->send_frame(forged);
    h.client->send_embedding("atk3", "e\x1b[2J", 0, client::Role::kLive, "fp",
                             std::vector<float>(4, 1.0f));
    EXPECT_THROW(h.client->follow_task("atk4", "t\x1b]0;x\x07"), client::ClientError);

    const auto count = [&](const std::string& code, const std::string& mention) {
      int n = 0;
      for (const auto& e : h.errors)
        if (e.code == code && e.text.find(mention) != std::string::npos) ++n;
      return n;
    };
    ASSERT_TRUE(h.pump_until([&] {
      return count("bad_task_id", "episode: is 3000000 characters long") >= 1 &&
             count("bad_task_id", "episode: contains \"\\n\"") >= 1 &&
             count("bad_task_id", "episode: contains \"\\x1b\"") >= 1 &&
             count("bad_task_id", "task_id: contains \"\\x1b\"") >= 1;
    })) <<
        [&] {
          std::string seen;
          for (const auto& e : h.errors) seen += "\n  " + e.code + ": " + e.text;
          return seen;
        }();
    for (const auto& e : h.errors) {
      EXPECT_LT(e.episode.size(), 200u) << e.code;
      EXPECT_EQ(e.episode.find('\n'), std::string::npos) << e.code;
    }
    // The good stream is served, and the heartbeat stays small.
    for (int k = 0; k < 5; ++k) {
      h.client->send_frame("good", "g", k, client::Role::kLive, scene(k));
      h.client->wait_goal("good", "g", k);
    }
    h.daemon->publish_status();
    const uvd::status_t status = h.client->wait_status();
    EXPECT_LT(status.getEncodedSize(), 64 * 1024);
    for (const auto& st : status.streams) EXPECT_LT(st.episode.size(), 200u) << st.stream;
  }
  spdlog::set_default_logger(previous);
  const std::string text = log.str();
  EXPECT_NE(text.find("rejected: stream 'atk'"), std::string::npos) << text.substr(0, 2000);
  EXPECT_EQ(text.find("\n2026-01-01T00:00:00.000 info forged"), std::string::npos);
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  EXPECT_LT(text.size(), 100'000u) << "ids copied into the log";
}

// Issue 22: after a refused BEGIN_DEMO (an id that exists, an empty id, a demo open on another
// stream) every frame and the END_DEMO got no_demo "send BEGIN_DEMO first", which sent users
// looking for a lost BEGIN_DEMO. They now get the refusal's own code and reason.
TEST(DaemonBadInput, ARefusedDemosFramesAndEndDemoGetTheRefusalNotNoDemo) {
  Harness h("refused_demo");
  h.client->begin_demo("cam0", "task");
  for (int t = 0; t < 90; ++t)
    h.client->send_frame("cam0", "task", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo("cam0", "task", 90);
  ASSERT_TRUE(h.client->wait_final_subgoals("cam0", "task").stored);
  h.client->begin_demo("open", "busy");  // stays open

  struct Refused {
    std::string stream, episode, code;
  };
  for (const Refused& r : {Refused{"re1", "task", "task_exists"}, Refused{"re2", "", "bad_task_id"},
                           Refused{"re3", "busy", "demo_active"}}) {
    const std::size_t before = h.errors.size();
    h.client->begin_demo(r.stream, r.episode);
    for (int t = 0; t < 3; ++t)
      h.client->send_frame(r.stream, r.episode, t, client::Role::kDemo, scene(t));
    h.client->end_demo(r.stream, r.episode, 3);
    const auto of_stream = [&] {
      std::vector<uvd::error_t> out;
      for (std::size_t i = before; i < h.errors.size(); ++i)
        if (h.errors[i].stream == r.stream) out.push_back(h.errors[i]);
      return out;
    };
    ASSERT_TRUE(h.pump_until([&] { return of_stream().size() >= 5; }))
        << r.code << ": " << of_stream().size() << " errors";
    for (const uvd::error_t& e : of_stream())
      EXPECT_EQ(e.code, r.code) << "frame " << e.frame_index << ": " << e.text;
  }
  // The next BEGIN_DEMO on the stream forgets the refusal: a new id is recorded and stored.
  h.client->begin_demo("re1", "task2");
  for (int t = 0; t < 90; ++t)
    h.client->send_frame("re1", "task2", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo("re1", "task2", 90);
  EXPECT_TRUE(h.client->wait_final_subgoals("re1", "task2").stored);
}

// Whatever a message holds, uvdd's log formatter keeps one event on one line and sends no
// control character to the terminal.
TEST(DaemonBadInput, LogLinesNeverHoldRawControlCharacters) {
  std::ostringstream log;
  spdlog::logger logger("escape", std::make_shared<spdlog::sinks::ostream_sink_mt>(log));
  logger.set_formatter(log_formatter("%l %v"));
  logger.warn("stream '{}': {}", "x\n2026-01-01T00:00:00.000 info forged", "\x1b[2J\xff");
  EXPECT_EQ(log.str(),
            "warning stream 'x\\x0a2026-01-01T00:00:00.000 info forged': \\x1b[2J\\xff\n");
}

}  // namespace
}  // namespace uvd::uvdd
