/// @file Hostile and faulty input over the real bus (inside the private network namespace):
/// each test is one finding of the hardening issue, sent as an attacker or a faulty sender on
/// the same network would, while a good stream must keep being served.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bot_core/image_t.hpp"
#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/shard.h"
#include "proto_lcm/task_file.h"
#include "tests/e2e/e2e_fixture.h"
#include "tests/proto_lcm/wire_bytes.h"

namespace uvd::e2e {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMaxInt = std::numeric_limits<int>::max();

using proto::testing::encoded;
using proto::testing::put_int32;

class Hardening : public E2e {
 protected:
  // Records task "t" on stream cam0 through the uvd CLI (at `fps`) and makes stream "good"
  // follow it.
  void record_task_and_follow(client::Client& client, int fps = 60) {
    const std::string demo = write_frames("demo", range(3 * kStage));
    ASSERT_EQ(run(cli("stream --frames " + demo + " --stream cam0 --demo t --fps " +
                      std::to_string(fps) + " --wait"))
                  .first,
              0);
    follow_task_t(client);
  }

  // Makes stream "good" follow task "t", noting its goals and every error.
  void follow_task_t(client::Client& client) {
    client.on_error([this](const uvd::error_t& e) { errors_.push_back(e); });
    client.on_goal([this](const uvd::goal_t& g) {
      if (g.stream != "good") return;
      good_goals_.push_back(Clock::now());
      good_frames_.push_back(g.frame_index);
      good_latencies_ms_.push_back(static_cast<double>(g.latency_us) / 1000.0);
    });
    client.follow_task("good", "t");
  }

  // Sends the good stream at 30 Hz for `frames` frames, calling `attack(i)` before frame i;
  // then waits for the outstanding goals. Returns the goals received.
  int serve_good_stream(client::Client& client, int frames,
                        const std::function<void(int)>& attack) {
    good_goals_.clear();
    good_frames_.clear();
    good_latencies_ms_.clear();
    const auto start = Clock::now();
    for (int i = 0; i < frames; ++i) {
      attack(i);
      const auto due = start + std::chrono::microseconds(33333) * i;
      while (Clock::now() < due) client.handle(1);
      client.send_frame("good", "g", i, client::Role::kLive, scene(i % (3 * kStage)));
    }
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (static_cast<int>(good_goals_.size()) < frames && Clock::now() < deadline)
      client.handle(50);
    return static_cast<int>(good_goals_.size());
  }

  // The longest time between two goals of the good stream, seconds.
  double longest_good_gap_s() const {
    double gap = 0;
    for (std::size_t k = 1; k < good_goals_.size(); ++k)
      gap =
          std::max(gap, std::chrono::duration<double>(good_goals_[k] - good_goals_[k - 1]).count());
    return gap;
  }

  // Pumps until an error with `code` on `stream` whose text contains `mention` arrives.
  const uvd::error_t* wait_error(client::Client& client, const std::string& code,
                                 const std::string& stream, const std::string& mention,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      for (const auto& e : errors_)
        if (e.code == code && e.stream == stream && e.text.find(mention) != std::string::npos)
          return &e;
      if (Clock::now() >= deadline) return nullptr;
      client.handle(20);
    }
  }

  std::string errors_with(const std::string& code) const {
    std::string out;
    for (const auto& e : errors_)
      if (e.code == code) out += "\n  stream '" + e.stream + "': " + e.text;
    return out;
  }

  std::vector<uvd::error_t> errors_;
  std::vector<Clock::time_point> good_goals_;
  std::vector<int> good_frames_;           // frame_index of each goal
  std::vector<double> good_latencies_ms_;  // daemon receive to publish
};

// Finding 1: a demo frame with frame_index 2^31-1 (or END_DEMO with num_frames 2^31-1) made a
// worker list every skipped index as missing: the daemon froze for 51 s and died of bad_alloc.
TEST_F(Hardening, HugeFrameIndexAndNumFramesAreRefusedWhileTheDaemonServes) {
  start_daemon();
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);
  const double rss_before = daemon_rss_mib();
  const int served = serve_good_stream(client, 60, [&](int i) {
    if (i == 5) {
      client.begin_demo("atk", "huge");
      client.send_frame("atk", "huge", 0, client::Role::kDemo, scene(0));
      client.send_frame("atk", "huge", kMaxInt, client::Role::kDemo, scene(1));
    }
    if (i == 20) {
      client.begin_demo("atk2", "huge2");
      client.send_frame("atk2", "huge2", 0, client::Role::kDemo, scene(0));
      client.end_demo("atk2", "huge2", kMaxInt);
    }
  });
  EXPECT_EQ(served, 60);
  EXPECT_LT(longest_good_gap_s(), 0.5);
  EXPECT_TRUE(wait_error(client, "demo_too_long", "atk", "frame_index: 2147483647"))
      << errors_with("demo_too_long");
  EXPECT_TRUE(wait_error(client, "demo_too_long", "atk2", "num_frames: 2147483647"))
      << errors_with("demo_too_long");
  // The tail up to the bound is missing: far more than max-missing-fraction, so not stored.
  EXPECT_TRUE(wait_error(client, "demo_incomplete", "atk2", "refused"))
      << errors_with("demo_incomplete");
  const uvd::status_t status = client.wait_status();
  EXPECT_GE(status.uptime_s, 1.0);
  const double rss_after = daemon_rss_mib();
  std::printf("daemon RSS %.1f MiB before, %.1f MiB after\n", rss_before, rss_after);
  EXPECT_LT(rss_after - rss_before, 100.0);
}

// Finding 2: length fields trusted before the message is checked. Each of these froze the
// daemon's bus thread for 12-21 s while it allocated up to 2.2 GB.
TEST_F(Hardening, LengthFieldsBeyondTheMessageAreRefusedBeforeDecoding) {
  start_daemon({"--bot-core", "ATK_CAM=atkcam"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);
  lcm::LCM raw(kUrl);
  ASSERT_TRUE(raw.good());

  uvd::frame_t frame{};
  frame.stream = "atk";
  frame.episode = "e";
  frame.role = uvd::frame_t::ROLE_LIVE;
  frame.image.encoding = uvd::image_data_t::ENCODING_JPEG;
  frame.image.data.assign(10000, 0xff);
  frame.image.size = 10000;
  std::vector<std::uint8_t> big_frame = encoded(frame);
  put_int32(big_frame, big_frame.size() - 10000 - 4, kMaxInt);  // image.size

  bot_core::image_t image{};
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_MJPEG;
  image.data.assign(10000, 0xff);
  image.size = 10000;
  const std::vector<std::uint8_t> bot_core_bytes = encoded(image);
  std::vector<std::uint8_t> big_image = bot_core_bytes;
  put_int32(big_image, 8 + 8 + 4 * 4, kMaxInt);  // size
  std::vector<std::uint8_t> many_metadata = bot_core_bytes;
  put_int32(many_metadata, many_metadata.size() - 4, 20'000'000);  // nmetadata

  uvd::control_t control{};
  control.stream = "atk";
  control.command = uvd::control_t::COMMAND_SET_TASK;
  std::vector<std::uint8_t> many_images = encoded(control);
  put_int32(many_images, many_images.size() - 4, 20'000'000);  // num_subgoal_images

  struct Attack {
    std::string channel;
    const std::vector<std::uint8_t>* bytes;
    std::string mention;
  };
  const std::vector<Attack> attacks = {
      {client.channels().frame, &big_frame, "image.size: declares 2147483647"},
      {"ATK_CAM", &big_image, "size: declares 2147483647"},
      {"ATK_CAM", &many_metadata, "nmetadata: declares 20000000"},
      {client.channels().control, &many_images, "num_subgoal_images: declares 20000000"},
  };
  const double rss_before = daemon_rss_mib();
  const int served = serve_good_stream(client, 90, [&](int i) {
    if (i % 10 == 5) {
      const Attack& a = attacks[(i / 10) % attacks.size()];
      raw.publish(a.channel, a.bytes->data(), static_cast<unsigned>(a.bytes->size()));
    }
  });
  EXPECT_EQ(served, 90);
  EXPECT_LT(longest_good_gap_s(), 0.5);
  for (const Attack& a : attacks)
    EXPECT_TRUE(wait_error(client, "malformed_message", "", a.mention))
        << "no malformed_message naming '" << a.mention << "'" << errors_with("malformed_message");
  const double rss_after = daemon_rss_mib();
  std::printf("daemon RSS %.1f MiB before, %.1f MiB after; longest gap between good goals %.3f s\n",
              rss_before, rss_after, longest_good_gap_s());
  EXPECT_LT(rss_after - rss_before, 100.0);
}

// Finding 3: a 10 KB JPEG whose header claims 6300 x 6300 passed the 40 Mpx cap and cost
// 1.3 s to decode; two streams sending it at 5 Hz cut a good 30 Hz stream to about 1 reward/s.
// Here four hostile streams send what costs most within the cap, and more than fits.
TEST_F(Hardening, ExpensiveImagesOnFourStreamsLeaveAGoodStreamItsFullRate) {
  // uvdd's default live queue (2, newest wins): a good frame that waits too long is dropped.
  start_daemon({"--live-queue", "2"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);
  // Flat images: the cheapest files for their pixel count, and decoding costs per pixel.
  const auto flat_jpeg = [](int width, int height) {
    return proto::encode(cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 120, 150)),
                         uvd::image_data_t::ENCODING_JPEG);
  };
  // A valid 6300 x 6300 JPEG (over the default cap; under the old 40 Mpx one it took 1.3 s).
  // The 10 KB cut of it is now refused as corrupt after the data that is there.
  const uvd::image_data_t huge = flat_jpeg(6300, 6300);
  const uvd::image_data_t at_cap = flat_jpeg(2560, 1600);  // the largest the default accepts
  std::printf("JPEG sizes: 6300 x 6300 %d bytes, 2560 x 1600 %d bytes\n", huge.size, at_cap.size);
  const auto hostile = [&](const std::string& stream, int i, const uvd::image_data_t& image) {
    uvd::frame_t f{};
    f.stream = stream;
    f.episode = "h";
    f.frame_index = i;
    f.role = uvd::frame_t::ROLE_LIVE;
    f.image = image;
    client.send_frame(f);
  };
  // Each of four hostile streams sends 40 images a second (far more than the two workers can
  // decode), five of them over the cap.
  int sent = 0;
  const int served = serve_good_stream(client, 90, [&](int) {
    for (int k = 0; k < 2; ++k, ++sent) {
      const uvd::image_data_t& image = sent % 8 == 0 ? huge : at_cap;
      for (const char* stream : {"hostile1", "hostile2", "hostile3", "hostile4"})
        hostile(stream, sent, image);
    }
  });
  ASSERT_GT(served, 0);
  std::vector<double> latencies_ms = good_latencies_ms_;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const double p50 = latencies_ms[latencies_ms.size() / 2];
  std::printf("good stream: %d of 90 goals, longest gap %.3f s, latency p50 %.1f ms p99 %.1f ms\n",
              served, longest_good_gap_s(), p50, latencies_ms[latencies_ms.size() * 99 / 100]);
  const uvd::status_t status = client.wait_status();
  for (const auto& st : status.streams)
    std::printf("  %s: received %lld, decoded %lld, rejected %lld, dropped %lld\n",
                st.stream.c_str(), static_cast<long long>(st.received),
                static_cast<long long>(st.decoded), static_cast<long long>(st.rejected),
                static_cast<long long>(st.dropped));
  std::string unanswered;
  for (int i = 0; i < 90; ++i)
    if (std::count(good_frames_.begin(), good_frames_.end(), i) == 0)
      unanswered += " " + std::to_string(i);
  // Jobs are not preempted: the first good frames can find both workers busy with hostile
  // images that started before the good stream did. From 0.5 s on, every frame is answered.
  int steady_missing = 0;
  for (int i = 15; i < 90; ++i)
    steady_missing += std::count(good_frames_.begin(), good_frames_.end(), i) == 0;
  EXPECT_EQ(steady_missing, 0) << "good frames without a goal:" << unanswered;
  EXPECT_GE(served, 85) << "good frames without a goal:" << unanswered;
  EXPECT_LT(longest_good_gap_s(), 0.2);
  // The good stream's frames find a worker at once: the one kept idle for it while the hostile
  // streams share the other (first come, first served, the median was 8-11 ms here).
  EXPECT_LT(p50, 5.0);
  EXPECT_TRUE(wait_error(client, "decode_failed", "hostile1", "exceeds the cap of 4096000"))
      << errors_with("decode_failed");
}

// Finding 6 of the first round: once max-streams ids were seen (junk ids create streams too),
// every new camera was refused until restart; then (finding 11 of the second round) for the
// full stream-idle-timeout, 600 s by default, renewable with a frame per id. Streams that never
// followed a task or began a demo now make room at once and are forgotten after
// unbound-stream-idle-timeout.
TEST_F(Hardening, ANewCameraIsServedAtOnceWhileJunkStreamIdsHoldEverySlot) {
  start_daemon({"--max-streams", "30", "--unbound-stream-idle-timeout", "2", "--demo-idle-timeout",
                "1"});  // stream-idle-timeout: the default 600 s
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);  // cam0 (a demo) and good (a task): two bound streams
  for (int k = 0; k < 40; ++k)
    client.send_frame("junk" + std::to_string(k), "x", 0, client::Role::kEmbedOnly, scene(0));
  const auto settle = Clock::now() + std::chrono::milliseconds(500);
  while (Clock::now() < settle) client.handle(10);

  const auto asked = Clock::now();
  client.follow_task("newcam", "t");  // throws too_many_streams on today's main
  client.send_frame("newcam", "r", 0, client::Role::kLive, scene(0));
  const uvd::goal_t goal = client.wait_goal("newcam", "r", 0);
  const double served_ms = std::chrono::duration<double, std::milli>(Clock::now() - asked).count();
  std::cout << "new camera followed and got its first goal in " << served_ms << " ms\n";
  EXPECT_EQ(goal.task_id, "t");
  EXPECT_LT(served_ms, 2000.0);
  // (Junk that arrived while the first junk streams' frames were still queued was refused:
  // a stream with a job is never evicted.)
  EXPECT_EQ(errors_with("too_many_streams").find("'newcam'"), std::string::npos);

  // The junk is forgotten after unbound-stream-idle-timeout, the bound streams are kept.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  uvd::status_t status{};
  do {
    status = client.wait_status();
  } while (status.num_streams > 3 && Clock::now() < deadline);
  EXPECT_EQ(status.num_streams, 3);       // cam0, good, newcam
  EXPECT_GE(status.streams_evicted, 28);  // every junk stream that got a slot
  client.send_frame("good", "g", 1, client::Role::kLive, scene(1));
  EXPECT_EQ(client.wait_goal("good", "g", 1).task_id, "t");
}

// Streams that follow a task or record a demo are never evicted to make room: with every slot
// bound, a new stream is refused (too_many_streams), naming the limit.
TEST_F(Hardening, BoundStreamsKeepTheirSlots) {
  start_daemon({"--max-streams", "2"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);  // cam0 and good
  EXPECT_THROW(client.follow_task("newcam", "t"), client::ClientError);
  ASSERT_TRUE(wait_error(client, "too_many_streams", "newcam", "max-streams = 2"))
      << errors_with("too_many_streams");
  client.send_frame("good", "g", 0, client::Role::kLive, scene(0));
  EXPECT_EQ(client.wait_goal("good", "g", 0).task_id, "t");
}

// Finding 7: demos without bounds: no length cap, a demo missing 37 % of its frames was
// stored, and an open demo whose END_DEMO was lost never timed out.
TEST_F(Hardening, DemosAreBoundedInLengthMissingShareAndIdleTime) {
  start_daemon({"--max-demo-frames", "50", "--demo-idle-timeout", "1.5"});
  client::Client client({kUrl, prefix_});
  client.on_error([this](const uvd::error_t& e) { errors_.push_back(e); });

  // Too long: frames from 50 on are refused; the first 50 are the task.
  client.begin_demo("cam1", "long");
  for (int t = 0; t < 60; ++t) client.send_frame("cam1", "long", t, client::Role::kDemo, scene(t));
  client.end_demo("cam1", "long", 60);
  const uvd::subgoals_t long_list = client.wait_final_subgoals("cam1", "long");
  EXPECT_TRUE(long_list.stored);
  EXPECT_EQ(long_list.num_frames, 50);
  EXPECT_EQ(long_list.num_missing, 0);
  EXPECT_TRUE(wait_error(client, "demo_too_long", "cam1", "frame_index: 50 is beyond"))
      << errors_with("demo_too_long");

  // 37 % missing: refused, not stored.
  client.begin_demo("cam2", "holes");
  int sent = 0;
  for (int t = 0; t < 40; ++t) {
    if (t % 8 < 3) continue;  // 3 of every 8 never sent
    client.send_frame("cam2", "holes", t, client::Role::kDemo, scene(t));
    ++sent;
  }
  client.end_demo("cam2", "holes", 40);
  const uvd::subgoals_t holes = client.wait_final_subgoals("cam2", "holes");
  EXPECT_FALSE(holes.stored);
  EXPECT_EQ(holes.num_missing, 40 - sent);
  EXPECT_TRUE(wait_error(client, "demo_incomplete", "cam2", "more than max-missing-fraction"))
      << errors_with("demo_incomplete");

  // END_DEMO lost: closed after demo-idle-timeout, stored with what arrived, and reported.
  client.begin_demo("cam3", "lost-end");
  for (int t = 0; t < 30; ++t)
    client.send_frame("cam3", "lost-end", t, client::Role::kDemo, scene(t));
  const auto start = Clock::now();
  const uvd::subgoals_t closed =
      client.wait_final_subgoals("cam3", "lost-end", std::chrono::seconds(10));
  const double waited_s = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_TRUE(closed.stored);
  EXPECT_EQ(closed.num_frames, 30);
  EXPECT_GE(waited_s, 1.0);
  EXPECT_TRUE(wait_error(client, "demo_timeout", "cam3", "END_DEMO never arrived"))
      << errors_with("demo_timeout");
  // The sender may repeat END_DEMO: the answer is the stored task's list, not an error.
  client.end_demo("cam3", "lost-end", 30);
  const uvd::subgoals_t again = client.wait_final_subgoals("cam3", "lost-end");
  EXPECT_TRUE(again.stored);
  EXPECT_EQ(again.subgoals, closed.subgoals);
  EXPECT_EQ(errors_with("no_demo"), "");

  client.request_tasks();
  std::vector<std::string> ids;
  for (const auto& t : client.wait_tasks().tasks) ids.push_back(t.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"long", "lost-end"}));
}

// Finding 5, output side: the final subgoal list of a long demo (720 subgoals with thumbnails)
// was one message larger than LCM delivers: the client timed out although the task was stored.
TEST_F(Hardening, ALongDemosSubgoalListArrivesInPagesOfOneDatagramEach) {
  start_daemon(many_subgoals_options());
  // Every message of the subgoals channel as the wire carries it.
  const std::unique_ptr<bus::Bus> spy_bus = bus::make_lcm_bus(kUrl);
  std::vector<int> wire_sizes;
  const bus::Subscription spy = spy_bus->subscribe<uvd::subgoals_t>(
      proto::Channels(prefix_).subgoals,
      [&](const uvd::subgoals_t& m, const bus::Received&) {
        wire_sizes.push_back(m.getEncodedSize());
      },
      5000);

  constexpr int kFrames = 1200;
  client::Client client({kUrl, prefix_});
  const uvd::subgoals_t list = record_zigzag_demo(client, "cam0", "long", kFrames);
  EXPECT_TRUE(list.stored);
  EXPECT_GE(list.num_subgoals, 700);
  EXPECT_EQ(list.num_frames, kFrames);
  EXPECT_EQ(list.num_subgoals, static_cast<int>(list.thumbnails.size()));
  EXPECT_EQ(list.num_subgoals, static_cast<int>(list.embeddings.size()));
  // As one message the list would not reach a receiver.
  EXPECT_GT(static_cast<std::size_t>(list.getEncodedSize()), proto::kMaxMessageBytes)
      << list.num_subgoals << " subgoals";

  // A process started later gets the same list from the stored task.
  client::Client late({kUrl, prefix_});
  const uvd::subgoals_t fetched = late.fetch_task_subgoals("long", std::chrono::seconds(20));
  EXPECT_EQ(fetched.subgoals, list.subgoals);
  EXPECT_EQ(fetched.budgets, list.budgets);
  EXPECT_EQ(fetched.embeddings, list.embeddings);
  ASSERT_EQ(fetched.thumbnails.size(), list.thumbnails.size());
  for (std::size_t k = 0; k < list.thumbnails.size(); ++k)
    EXPECT_EQ(fetched.thumbnails[k].data, list.thumbnails[k].data) << k;

  // No message on the wire exceeded the page budget (--max-output-bytes, 60,000 by default).
  while (spy_bus->handle(200) > 0) {
  }
  ASSERT_GT(wire_sizes.size(), 2u * (static_cast<std::size_t>(list.getEncodedSize()) / 60000));
  EXPECT_LE(*std::max_element(wire_sizes.begin(), wire_sizes.end()), 60000);
  std::cout << "long demo: " << list.num_subgoals << " subgoals, " << list.getEncodedSize()
            << " bytes as one list; " << wire_sizes.size() << " messages on the wire, largest "
            << *std::max_element(wire_sizes.begin(), wire_sizes.end()) << " bytes\n";
}

// Finding 8: a live stream with no task got one error per frame (459 per second at 500 Hz).
TEST_F(Hardening, RepeatedErrorsAreRateLimitedAndCounted) {
  start_daemon({"--error-burst", "5", "--error-rate", "2", "--no-task-reminder", "1"});
  client::Client client({kUrl, prefix_});
  std::map<std::string, int> published;  // by stream
  std::map<std::string, std::string> last_text;
  client.on_error([&](const uvd::error_t& e) {
    ++published[e.stream];
    last_text[e.stream] = e.text;
  });
  // Two streams flood for 3 s at 200 Hz each: "badrole" with frames of an unknown role
  // (bad_field, the general limit), "notask" with live frames but no task (no_task: one error,
  // then a reminder per --no-task-reminder).
  const cv::Mat small = scene(0)(cv::Rect(0, 0, 16, 16)).clone();
  const int frames = 600;
  const auto start = Clock::now();
  for (int i = 0; i < frames; ++i) {
    while (Clock::now() < start + std::chrono::microseconds(5000) * i) client.handle(1);
    client.send_frame("notask", "r", i, client::Role::kLive, small, client::Encoding::kRgb8);
    client.send_frame("badrole", "r", i, static_cast<client::Role>(9), small,
                      client::Encoding::kRgb8);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  while (client.handle(300) > 0) {
  }
  const uvd::status_t status = client.wait_status();
  const auto stream = [&](const std::string& id) {
    const auto s = std::find_if(status.streams.begin(), status.streams.end(),
                                [&](const uvd::stream_status_t& x) { return x.stream == id; });
    EXPECT_TRUE(s != status.streams.end()) << id;
    return *s;
  };
  const uvd::stream_status_t badrole = stream("badrole");
  const uvd::stream_status_t notask = stream("notask");
  std::printf(
      "in %.1f s: badrole %d errors published for %lld rejected frames, notask %d for "
      "%lld (status no_task_frames %lld); %lld suppressed\n",
      seconds, published["badrole"], static_cast<long long>(badrole.rejected), published["notask"],
      static_cast<long long>(notask.rejected), static_cast<long long>(notask.no_task_frames),
      static_cast<long long>(status.errors_suppressed));
  // The general limit: the burst, then 2 per second.
  EXPECT_GE(published["badrole"], 5);
  EXPECT_LE(published["badrole"], 5 + static_cast<int>(2 * seconds) + 2);
  EXPECT_EQ(badrole.rejected, frames);  // every frame still counts as rejected
  EXPECT_NE(last_text["badrole"].find("suppressed since the previous one"), std::string::npos)
      << last_text["badrole"];
  // No task: one error, then one reminder a second, saying how many frames were refused.
  EXPECT_GE(published["notask"], 1 + static_cast<int>(seconds) - 1);
  EXPECT_LE(published["notask"], 1 + static_cast<int>(seconds) + 1);
  EXPECT_GT(notask.no_task_frames, frames / 2);
  EXPECT_EQ(notask.no_task_frames, notask.rejected);
  EXPECT_NE(last_text["notask"].find("live frame(s) of this stream refused so far"),
            std::string::npos)
      << last_text["notask"];
  EXPECT_EQ(status.errors_suppressed + published["badrole"] + published["notask"],
            badrole.rejected + notask.rejected);
}

// Finding 10 of the second round: a flood with a new invalid stream id per message passed every
// per-id budget (3,000 errors/s at 3,000 msg/s). All errors together are held to
// --error-total-burst and --error-total-rate, and a good stream's own error still goes out.
TEST_F(Hardening, AFloodOfNewInvalidStreamIdsIsHeldToTheTotalErrorBudget) {
  start_daemon({"--error-total-burst", "50", "--error-total-rate", "20"});
  client::Client client({kUrl, prefix_});
  int published = 0;
  client.on_error([&](const uvd::error_t& e) {
    if (e.code == "bad_stream") ++published;
  });
  const cv::Mat small = scene(0)(cv::Rect(0, 0, 16, 16)).clone();
  const int messages = 2000;
  const auto start = Clock::now();
  for (int i = 0; i < messages; ++i) {  // 1,000 per second, each from a new bad id
    while (Clock::now() < start + std::chrono::microseconds(1000) * i) client.handle(0);
    client.send_frame("bad id " + std::to_string(i), "r", 0, client::Role::kLive, small,
                      client::Encoding::kRgb8);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  while (client.handle(300) > 0) {
  }
  std::printf("in %.1f s, %d messages with new bad stream ids: %d errors published (%.0f/s)\n",
              seconds, messages, published, published / seconds);
  EXPECT_GE(published, 50);
  EXPECT_LE(published, 50 + static_cast<int>(20 * (seconds + 1)) + 5);
  const uvd::status_t status = client.wait_status();
  EXPECT_GE(status.errors_suppressed, messages - published - 5);
  // The budget refills: a lone error a second later is published.
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  bool told = false;
  client.on_error([&](const uvd::error_t& e) { told = told || e.stream == "late one"; });
  client.send_frame("late one", "r", 0, client::Role::kLive, small, client::Encoding::kRgb8);
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  while (!told && Clock::now() < deadline) client.handle(50);
  EXPECT_TRUE(told);
}

// Isolation: an allow-list of stream ids, and per-stream message rate and frame size limits.
TEST_F(Hardening, AllowListRateAndSizeLimitsLeaveOtherStreamsServed) {
  start_daemon({"--allow-streams", "good", "--allow-streams", "cam*", "--max-stream-rate", "100",
                "--max-frame-bytes", "200000"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);
  const cv::Mat small = scene(0)(cv::Rect(0, 0, 16, 16)).clone();
  cv::Mat noise(400, 400, CV_8UC3);
  cv::randu(noise, 0, 255);
  const int served = serve_good_stream(client, 90, [&](int i) {
    if (i == 3) client.send_frame("intruder", "x", 0, client::Role::kEmbedOnly, small);
    if (i == 6)  // 480,000 bytes of raw pixels
      client.send_frame("cam9", "x", 0, client::Role::kEmbedOnly, noise, client::Encoding::kRgb8);
    if (i >= 10 && i < 40)  // 20 per good frame: 600 a second
      for (int k = 0; k < 20; ++k)
        client.send_frame("camflood", "x", i * 20 + k, client::Role::kEmbedOnly, small,
                          client::Encoding::kRgb8);
  });
  EXPECT_EQ(served, 90);
  EXPECT_TRUE(wait_error(client, "stream_not_allowed", "intruder", "matches no allow-streams"))
      << errors_with("stream_not_allowed");
  EXPECT_TRUE(wait_error(client, "too_large", "cam9", "over max-frame-bytes = 200000"))
      << errors_with("too_large");
  EXPECT_TRUE(wait_error(client, "rate_limited", "camflood", "max-stream-rate = 100"))
      << errors_with("rate_limited");
  const uvd::status_t status = client.wait_status();
  for (const auto& st : status.streams) {
    EXPECT_NE(st.stream, "intruder");  // never tracked
    if (st.stream == "camflood") {
      std::printf("camflood: admitted %lld, rejected %lld of 600 sent in 1 s\n",
                  static_cast<long long>(st.received), static_cast<long long>(st.rejected));
      EXPECT_GT(st.rejected, 300);
      EXPECT_LT(st.received, 250);  // admitted: the burst of 100 and 100 per second
    }
  }
  // The client refuses what would vanish on the way.
  cv::Mat huge(1500, 1500, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THROW(
      client.send_frame("good", "g", 99, client::Role::kLive, huge, client::Encoding::kRgb8),
      std::invalid_argument);
}

// Issue 23 (second round), finding 2: a task file with byte 0xFF in its encoder was loaded and
// published, and `uvd tasks list --json` failed for the whole library (JSON error 316). Now
// uvdd refuses that file by name and lists the others.
TEST_F(Hardening, ATaskFileThatIsNotTextIsRefusedByNameAndTheLibraryListed) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait")).first,
            0);
  daemon_.reset();
  const fs::path tasks = dir_ / "data" / "tasks";
  uvd::task_t bad = proto::read_task_file((tasks / "t.task").string());
  bad.id = "bad";
  bad.encoder =
      "pix\xff"
      "el";
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(bad.getEncodedSize()));
  bad.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  std::ofstream(tasks / "bad.task", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  start_daemon();
  const auto [rc, out] = run(cli("tasks list --json"));
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("\"id\": \"t\""), std::string::npos) << out;
  EXPECT_EQ(out.find("bad"), std::string::npos) << out;
  std::ifstream log_file(dir_ / "uvdd.log");
  const std::string log((std::istreambuf_iterator<char>(log_file)),
                        std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("bad.task: encoder: byte 3 (0xff) is not valid UTF-8"), std::string::npos)
      << log;
}

// Issue 23, finding 2: names in a task list were printed raw, so a name holding terminal escape
// sequences (here from a publisher that is not uvdd, answering LIST_TASKS) could retitle or
// clear the user's terminal. `uvd tasks list` prints them escaped, and --json as JSON.
TEST_F(Hardening, TaskNamesFromTheBusArePrintedEscaped) {
  lcm::LCM raw(kUrl);
  ASSERT_TRUE(raw.good());
  struct Answerer {
    lcm::LCM* lcm;
    std::string tasks_channel;
    uvd::task_list_t list;
    int answered = 0;
  } answerer{&raw, prefix_ + "TASKS", {}, 0};
  uvd::task_info_t evil{};
  evil.id = "evil\x1b]0;owned\x07\x1b[2J";
  evil.encoder = "e\xff";
  evil.dim = 3;
  evil.num_frames = 1;
  evil.num_subgoals = 1;
  evil.subgoals = {0};
  evil.budgets = {1};
  answerer.list.num_pages = 1;
  answerer.list.total_tasks = 1;
  answerer.list.num_tasks = 1;
  answerer.list.tasks = {evil};
  raw.subscribeFunction<uvd::control_t, Answerer*>(
      prefix_ + "CONTROL",
      [](const lcm::ReceiveBuffer*, const std::string&, const uvd::control_t* c, Answerer* a) {
        if (c->command != uvd::control_t::COMMAND_LIST_TASKS) return;
        a->list.utime = c->utime;
        a->lcm->publish(a->tasks_channel, &a->list);
        ++a->answered;
      },
      &answerer);
  std::pair<int, std::string> text;
  std::pair<int, std::string> json;
  std::atomic<bool> done{false};
  std::thread cli_thread([&] {
    text = run(cli("tasks list --timeout 5"));
    json = run(cli("tasks list --json --timeout 5"));
    done = true;
  });
  while (!done) raw.handleTimeout(50);
  cli_thread.join();
  EXPECT_GE(answerer.answered, 2);
  EXPECT_EQ(text.first, 0) << text.second;
  EXPECT_EQ(text.second.find('\x1b'), std::string::npos) << text.second;
  EXPECT_EQ(text.second.find('\x07'), std::string::npos) << text.second;
  EXPECT_NE(text.second.find("evil\\x1b]0;owned\\x07\\x1b[2J"), std::string::npos) << text.second;
  EXPECT_NE(text.second.find("e\\xff"), std::string::npos) << text.second;
  EXPECT_EQ(json.first, 0) << json.second;
  EXPECT_NE(json.second.find("\"e\xef\xbf\xbd\""), std::string::npos) << json.second;  // U+FFFD
}

// Second round, finding 12: clients decoded uvdd's outputs without the daemon's length checks.
// 40-byte status_t / subgoals_t / task_list_t messages declaring 1e7-5e8 elements took `uvd
// monitor` to 2.0 GB. Every client decodes through the bus, which now checks every type.
TEST_F(Hardening, AClientRefusesOutputsDeclaringMoreThanTheirBytes) {
  start_daemon();
  const fs::path log = dir_ / "monitor.log";
  Process monitor({UVD_BIN, "monitor", "--lcm-url", kUrl, "--prefix", prefix_, "--timeout", "30"},
                  log.string());
  const auto peak_mib = [&] {
    std::ifstream status("/proc/" + std::to_string(monitor.pid()) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    return -1.0;
  };
  const auto shown = [&] {
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return text;
  };
  // Up once it shows the daemon's first heartbeat (seconds on a loaded machine).
  for (int i = 0; i < 150 && shown().find("every stream") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_NE(shown().find("every stream"), std::string::npos) << shown();
  const double peak_before = peak_mib();

  // The messages: 40-odd bytes each.
  uvd::status_t status{};
  std::vector<std::uint8_t> many_streams = encoded(status);
  put_int32(many_streams, many_streams.size() - 4 - 8 - 8, 10'000'000);  // num_streams
  uvd::subgoals_t subgoals{};
  subgoals.num_pages = 1;
  std::vector<std::uint8_t> many_subgoals = encoded(subgoals);
  put_int32(many_subgoals, many_subgoals.size() - 4 - 4 - 4 - 8, 500'000'000);  // num_subgoals
  uvd::task_list_t tasks{};
  tasks.num_pages = 1;
  std::vector<std::uint8_t> many_tasks = encoded(tasks);
  put_int32(many_tasks, many_tasks.size() - 4, 10'000'000);  // num_tasks
  EXPECT_LE(std::max({many_streams.size(), many_subgoals.size(), many_tasks.size()}), 100u);
  lcm::LCM raw(kUrl);
  ASSERT_TRUE(raw.good());
  const proto::Channels ch(prefix_);
  for (int i = 0; i < 3; ++i) {
    raw.publish(ch.status, many_streams.data(), static_cast<unsigned>(many_streams.size()));
    raw.publish(ch.subgoals, many_subgoals.data(), static_cast<unsigned>(many_subgoals.size()));
    raw.publish(ch.tasks, many_tasks.data(), static_cast<unsigned>(many_tasks.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  // Then the daemon's heartbeats are shown again: two more after the attack.
  const std::size_t before = shown().size();
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < deadline) {
    const std::string text = shown();
    std::size_t heartbeats = 0;
    for (std::size_t at = text.find("every stream", before); at != std::string::npos;
         at = text.find("every stream", at + 1))
      ++heartbeats;
    if (heartbeats >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double peak_after = peak_mib();
  std::printf("uvd monitor peak RSS %.1f MiB before the hostile messages, %.1f MiB after\n",
              peak_before, peak_after);
  EXPECT_LT(peak_after - peak_before, 50.0);
  const std::string text = shown();
  EXPECT_NE(text.find("every stream", before), std::string::npos) << text;
  EXPECT_NE(text.find("cannot decode a status_t: num_streams: declares 10000000"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("cannot decode a subgoals_t: num_subgoals: declares 500000000"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("cannot decode a task_list_t: num_tasks: declares 10000000"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace uvd::e2e

namespace uvd::e2e {
namespace {

// Issue 23, finding 6: uvdd stopped (SIGSTOP) under load, then continued (SIGCONT). The frames
// sent meanwhile wait in the socket buffer and reach the daemon at once: it answered goals for
// frames seconds old (19.8 s in the issue) and the burst got the good stream rate_limited. Live
// frames older than live-frame-deadline-ms are now dropped and counted, not answered; a demo
// recorded across the pause keeps every frame that reached the host and is stored.
TEST_F(Hardening, AfterSigstopAndSigcontStaleLiveFramesAreDroppedAndTheDemoIsStored) {
  // A rate limit whose 1 s burst (40) is less than the good stream's backlog (4 s at 30 Hz) and
  // more than the demo's (4 s at 5 Hz).
  start_daemon({"--max-stream-rate", "40", "--live-frame-deadline-ms", "1000"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client, 30);  // within the rate limit
  std::vector<double> ages_s;          // of each good goal's frame when the goal was published
  std::vector<int> aged_frames;
  client.on_goal([&](const uvd::goal_t& g) {
    if (g.stream != "good") return;
    good_frames_.push_back(g.frame_index);
    ages_s.push_back(static_cast<double>(g.utime - g.frame_utime) * 1e-6);
  });
  constexpr int kFrames = 30 * 9;  // 9 s at 30 Hz
  constexpr int kStopAt = 60;      // 2 s in, stopped for 4 s
  constexpr int kContAt = kStopAt + 120;
  client.begin_demo("rec", "across");
  int demo_frames = 0;
  const auto start = Clock::now();
  for (int i = 0; i < kFrames; ++i) {
    if (i == kStopAt) daemon_->signal(SIGSTOP);
    if (i == kContAt) daemon_->signal(SIGCONT);
    const auto due = start + std::chrono::microseconds(33333) * i;
    while (Clock::now() < due) client.handle(1);
    client.send_frame("good", "g", i, client::Role::kLive, scene(i % (3 * kStage)));
    if (i % 6 == 0) {
      client.send_frame("rec", "across", demo_frames, client::Role::kDemo,
                        scene(demo_frames % (3 * kStage)));
      ++demo_frames;
    }
  }
  const uvd::subgoals_t demo =
      client.finish_demo("rec", "across", demo_frames, std::chrono::seconds(20));
  const auto drain = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < drain) client.handle(20);

  int late = 0;
  double oldest_s = 0;
  std::string late_frames;
  for (std::size_t k = 0; k < ages_s.size(); ++k) {
    if (ages_s[k] > 1.0) {
      ++late;
      late_frames += " " + std::to_string(good_frames_[k]);
    }
    oldest_s = std::max(oldest_s, ages_s[k]);
  }
  // Every frame sent from 1 s after SIGCONT on is answered.
  int unanswered_after = 0;
  for (int i = kContAt + 30; i < kFrames; ++i)
    unanswered_after += std::count(good_frames_.begin(), good_frames_.end(), i) == 0;
  const uvd::status_t status = client.wait_status();
  std::int64_t dropped = -1;
  for (const auto& st : status.streams)
    if (st.stream == "good") dropped = st.dropped;
  int rate_limited = 0;
  for (const auto& e : errors_) rate_limited += e.code == "rate_limited" && e.stream == "good";
  std::printf(
      "good stream: %zu goals of %d frames, %d for frames over 1 s old (oldest %.2f s), %d "
      "rate_limited errors, %lld dropped; demo across the pause: %d of %d frames, %d missing, "
      "stored %d\n",
      ages_s.size(), kFrames, late, oldest_s, rate_limited, static_cast<long long>(dropped),
      demo.num_frames, demo_frames, demo.num_missing, demo.stored);
  // A frame inside uvdd at the instant it stops (taken by one of the two workers, past its
  // checks) is answered after the pause; every frame that waited is dropped. Before: 40.
  EXPECT_LE(late, 2) << "oldest frame answered: " << oldest_s
                     << " s; frames over 1 s old:" << late_frames;
  EXPECT_EQ(rate_limited, 0) << errors_with("rate_limited");
  EXPECT_EQ(unanswered_after, 0);
  EXPECT_GE(dropped, 60);  // at least the 3 s of frames sent more than 1 s before SIGCONT
  EXPECT_TRUE(demo.stored);
  EXPECT_EQ(demo.num_frames, demo_frames);
  EXPECT_EQ(demo.num_missing, 0);
  std::ifstream log_file(dir_ / "uvdd.log");
  const std::string log((std::istreambuf_iterator<char>(log_file)),
                        std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("older than live-frame-deadline-ms"), std::string::npos) << log;
}

}  // namespace
}  // namespace uvd::e2e

namespace uvd::e2e {
namespace {

// Issue 23, finding 8: the demo queue was bounded by count (4,096 frames of up to 4 MiB per
// stream), so two streams of big demo frames took 1.74 GB; and SIGTERM finished every queued
// frame, so a queue of slow-to-decode ones (PNG "bombs", small files of many flat pixels) held
// the daemon for more than 10 s. Queues are now bounded in bytes too (stream-queue-bytes; the
// rest is demo_overflow) and a stop discards what is still queued after shutdown-timeout.
TEST_F(Hardening, QueuesAreBoundedInBytesAndSigtermIsPromptWhateverIsQueued) {
  // One worker: 25 frames a second of each stream are more than it decodes (~0.05 s each on a
  // quiet machine, more on a loaded one). Each queue holds 3 such frames (4 MiB, the smallest
  // --max-frame-bytes allows), so it overflows on any machine; a shutdown-timeout of 0 discards
  // what is queued at the stop (on a quiet machine the queue drains in ~0.3 s).
  start_daemon({"--max-stream-rate", "100000", "--stream-queue-bytes", "4194304",
                "--shutdown-timeout", "0", "--workers", "1"});
  client::Client client({kUrl, prefix_});
  client.on_error([this](const uvd::error_t& e) { errors_.push_back(e); });
  int queued = 0;  // the most frames waiting in both queues at a heartbeat
  client.on_status([&](const uvd::status_t& status) {
    int depth = 0;
    for (const auto& st : status.streams) depth += st.queue_depth;
    queued = std::max(queued, depth);
  });
  // A flat 2560 x 1600 PNG (4.1 Mpx, the default cap: slow to decode, tiny to send) with 1 MB
  // appended after its end (never read by the decoder): 1 MB on the wire, as slow as a bomb.
  uvd::image_data_t image = proto::encode(cv::Mat(1600, 2560, CV_8UC3, cv::Scalar(90, 120, 150)),
                                          uvd::image_data_t::ENCODING_PNG);
  image.data.resize(image.data.size() + 1'000'000, 0);
  image.size = static_cast<int>(image.data.size());
  // What one such frame costs a worker on this (shared) machine now: the slowest of 3 decodes.
  double job_s = 0;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = Clock::now();
    ASSERT_EQ(proto::decode(image).cols, 2560);
    job_s = std::max(job_s, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double rss_before = daemon_rss_mib();
  const std::vector<std::string> streams = {"bomb1", "bomb2"};
  for (const auto& s : streams) client.begin_demo(s, s + "-demo");
  constexpr int kPerStream = 100;  // 4 s at 25 Hz each
  const auto start = Clock::now();
  for (int i = 0; i < kPerStream; ++i) {
    const auto due = start + std::chrono::milliseconds(40) * i;
    while (Clock::now() < due) client.handle(1);
    for (const auto& s : streams) {
      uvd::frame_t f{};
      f.stream = s;
      f.episode = s + "-demo";
      f.frame_index = i;
      f.role = uvd::frame_t::ROLE_DEMO;
      f.image = image;
      client.send_frame(f);
    }
  }
  const double rss_full = daemon_rss_mib();
  int overflow = 0;
  for (const auto& e : errors_)
    overflow += e.code == "demo_overflow" && e.text.find("bytes") != std::string::npos;

  const auto term = Clock::now();
  daemon_->signal(SIGTERM);
  const int rc = daemon_->wait();
  const double exit_s = std::chrono::duration<double>(Clock::now() - term).count();
  daemon_.reset();
  std::printf(
      "2 streams x %d demo frames of %d bytes (%.3f s to decode): RSS %.0f -> %.0f MiB, %d frames "
      "queued, %d demo_overflow errors naming bytes; SIGTERM: exit %d after %.2f s\n",
      kPerStream, image.size, job_s, rss_before, rss_full, queued, overflow, rc, exit_s);
  // 2 x 4 MiB queued, and the worker's decoding (4 Mpx, a few copies).
  EXPECT_LT(rss_full - rss_before, 100.0);
  EXPECT_LE(queued, 2 * 4);
  EXPECT_GT(overflow, 0) << errors_with("demo_overflow");
  EXPECT_EQ(rc, 0);
  // shutdown-timeout (0 s), then the job the worker is running, and a margin for the exit.
  EXPECT_LT(exit_s, job_s + 1.5);
  std::ifstream log_file(dir_ / "uvdd.log");
  const std::string log((std::istreambuf_iterator<char>(log_file)),
                        std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("queued jobs discarded"), std::string::npos) << log;
}

// A task of `frames` rows of `dim` random values with `subgoals` evenly spaced subgoals, each
// with `thumbnail` (taken from a real task), written into `tasks` as ID.task.
void write_wide_task(const fs::path& tasks, const std::string& id, int frames, int dim,
                     int subgoals, const uvd::image_data_t& thumbnail) {
  uvd::task_t task{};
  task.created_utime = bus::now_utime();
  task.id = id;
  task.encoder = "wide-test-encoder";
  task.min_interval = 1;
  task.gamma = 0.1;
  task.num_frames = frames;
  task.dim = dim;
  cv::RNG rng(7);
  task.embeddings.assign(frames, std::vector<float>(dim));
  for (auto& row : task.embeddings)
    for (float& v : row) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  for (int f = 0; f < frames; ++f) {
    task.frame_indices.push_back(f);
    task.labels.push_back(std::min(subgoals - 1, f * subgoals / frames));
  }
  task.num_subgoals = subgoals;
  int previous = -1;
  for (int k = 0; k < subgoals; ++k) {
    const int row = (k + 1) * frames / subgoals - 1;
    task.subgoals.push_back(row);
    task.budgets.push_back(row - previous);
    task.thumbnails.push_back(thumbnail);
    previous = row;
  }
  proto::validate_task(task);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(task.getEncodedSize()));
  task.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  std::ofstream(tasks / (id + ".task"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// Issue 23, finding 4: a 45-byte GET_TASK for a task of 65,536-d embeddings got a 3.67 MB answer
// (pages of 262 KB, over max-output-bytes), built and sent on the bus thread: at 100 requests a
// second the good stream got no goal for 12.4 s. Library requests are now rate-limited per
// requester and in total, answered off the bus thread within library-output-rate bytes a
// second, and a page never exceeds max-output-bytes (an answer that cannot be split so is
// refused with too_large).
TEST_F(Hardening, AFloodOfGetTaskRequestsLeavesAGoodStreamServed) {
  // The good stream's task first; then the wide task is added while the daemon is down.
  start_daemon();
  client::Client setup({kUrl, prefix_});
  {
    const std::string demo = write_frames("demo", range(3 * kStage));
    ASSERT_EQ(run(cli("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait")).first,
              0);
  }
  daemon_.reset();
  const fs::path tasks = dir_ / "data" / "tasks";
  const uvd::task_t t = proto::read_task_file((tasks / "t.task").string());
  // 28 frames (7 MB to load at start), 14 subgoals: a 3.7 MB answer.
  write_wide_task(tasks, "wide", 28, 65536, 14, t.thumbnails.at(0));
  // Pages big enough for one 65,536-d subgoal: the flood's answers are served, not refused.
  start_daemon({"--max-output-bytes", "300000"});

  const std::unique_ptr<bus::Bus> spy_bus = bus::make_lcm_bus(kUrl);
  std::int64_t answer_bytes = 0;
  int largest_page = 0;
  const bus::Subscription spy = spy_bus->subscribe<uvd::subgoals_t>(
      proto::Channels(prefix_).subgoals,
      [&](const uvd::subgoals_t& m, const bus::Received&) {
        if (m.episode != "wide") return;
        answer_bytes += m.getEncodedSize();
        largest_page = std::max(largest_page, m.getEncodedSize());
      },
      100000);
  client::Client client({kUrl, prefix_});
  follow_task_t(client);
  lcm::LCM flood(kUrl);
  ASSERT_TRUE(flood.good());
  uvd::control_t get{};
  get.command = uvd::control_t::COMMAND_GET_TASK;
  get.task_id = "wide";
  get.num_frames = -1;
  const std::vector<std::uint8_t> request = encoded(get);
  int requests = 0;
  const auto flood_start = Clock::now();
  // 100 requests a second for 5 s: 3 per good frame, from 10 requester names and none.
  const int served = serve_good_stream(client, 150, [&](int i) {
    for (int k = 0; k < 3; ++k, ++requests) {
      uvd::control_t c = get;
      c.stream = requests % 11 == 0 ? "" : "req" + std::to_string(requests % 11);
      const std::vector<std::uint8_t> bytes = encoded(c);
      flood.publish(client.channels().control, bytes.data(), static_cast<unsigned>(bytes.size()));
    }
    spy_bus->handle(0);
    (void)i;
  });
  const auto drain = Clock::now() + std::chrono::seconds(2);
  while (Clock::now() < drain) spy_bus->handle(20);
  const double flood_s = std::chrono::duration<double>(Clock::now() - flood_start).count();
  std::vector<double> latencies_ms = good_latencies_ms_;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const double p99 = latencies_ms.empty() ? -1 : latencies_ms[latencies_ms.size() * 99 / 100];
  std::printf(
      "%d GET_TASK requests of %zu bytes: %lld answer bytes in %.1f s (largest page %d); good "
      "stream %d of 150 goals, longest gap %.3f s, latency p99 %.1f ms\n",
      requests, request.size(), static_cast<long long>(answer_bytes), flood_s, largest_page, served,
      longest_good_gap_s(), p99);
  EXPECT_EQ(served, 150);
  // Loose bounds: this machine is shared (the figure was 12.4 s without a goal).
  EXPECT_LT(longest_good_gap_s(), 1.0);
  EXPECT_LT(p99, 250.0);
  EXPECT_LE(largest_page, 300000);
  // library-output-rate (8 MB/s by default) from the first request to the end of the drain,
  // plus its 1 s burst.
  EXPECT_LE(static_cast<double>(answer_bytes), (flood_s + 1.0) * 8e6);
  EXPECT_TRUE(wait_error(client, "rate_limited", "req1", "GET_TASK"))
      << errors_with("rate_limited");
  // An honest client (one request a second until the answer) still gets the task.
  client::Client late({kUrl, prefix_});
  EXPECT_EQ(late.fetch_task_subgoals("wide", std::chrono::seconds(10)).num_subgoals, 14);
}

// The first stream id of the form `base`0, `base`1, ... that shard `index` of 2 serves.
std::string stream_of_shard(const std::string& base, int index) {
  for (int k = 0;; ++k)
    if (proto::shard_of(base + std::to_string(k), 2) == index) return base + std::to_string(k);
}

// Issue 23, finding 5: after a big task was written, the bus thread read the new file in
// refresh() (on every other daemon sharing the data directory, and on the daemon that stored
// it when its heartbeat's refresh came before the store had registered the task): for a 262 MB
// task the good stream on the same daemon had a 4.5 s gap, the other shard's 2.96 s. Task files
// are now read only when a task is first needed, never on the bus thread; a rescan reads a new
// file's summary (a few KB) on the library's thread.
TEST_F(Hardening, StoringABigTaskLeavesTheGoodStreamsOfBothShardsServed) {
  // Two daemons on one data directory; a good stream on each follows a small task while a big
  // demo recorded on the first is stored.
  const std::vector<std::string> options = {"--max-stream-rate",        "100000",
                                            "--provisional-interval",   "0",
                                            "--live-frame-deadline-ms", "0"};
  std::vector<std::string> first = options;
  first.insert(first.end(), {"--shard", "0/2"});
  start_daemon(first);
  std::vector<std::string> second_argv = {UVDD_BIN,
                                          "--lcm-url",
                                          kUrl,
                                          "--prefix",
                                          prefix_,
                                          "--data-dir",
                                          (dir_ / "data").string(),
                                          "--shard",
                                          "1/2",
                                          "--live-queue",
                                          "64",
                                          "--log-level",
                                          "info"};
  second_argv.insert(second_argv.end(), options.begin(), options.end());
  Process second(second_argv, (dir_ / "uvdd1.log").string());
  const std::array<std::string, 2> good = {stream_of_shard("good", 0), stream_of_shard("good", 1)};
  const std::string big_stream = stream_of_shard("big", 0);
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(
      run(cli("stream --frames " + demo + " --stream " + good[0] + " --demo t --fps 60 --wait"))
          .first,
      0);
  client::Client client({kUrl, prefix_});
  client.on_error([this](const uvd::error_t& e) { errors_.push_back(e); });
  std::map<std::string, std::vector<Clock::time_point>> goals;
  client.on_goal([&](const uvd::goal_t& g) { goals[g.stream].push_back(Clock::now()); });
  bool stored = false;
  client.on_subgoals([&](const uvd::subgoals_t& s) {
    stored = stored || (s.episode == "big" && s.is_final && s.stored);
  });
  int embedded = 0;
  client.on_embedding([&](const uvd::embedding_t& e) { embedded += e.episode == "big"; });
  for (const auto& stream : good) client.follow_task(stream, "t");

  // The big demo's frames first (200 frames of 65,536-d embeddings: a 52 MB task file), at 60
  // a second; its END_DEMO comes while the good streams run.
  constexpr int kBigFrames = 200;
  constexpr int kDim = 65536;
  std::vector<float> values(kDim);
  cv::RNG rng(5);
  client.begin_demo(big_stream, "big");
  const auto sending = Clock::now();
  for (int t = 0; t < kBigFrames; ++t) {
    const auto due = sending + std::chrono::microseconds(16667) * t;
    while (Clock::now() < due) client.handle(1);
    for (float& v : values) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    client.send_embedding(big_stream, "big", t, client::Role::kDemo, "big-test-encoder", values);
  }
  for (auto until = Clock::now() + std::chrono::seconds(20);
       embedded < kBigFrames && Clock::now() < until;)
    client.handle(50);
  ASSERT_EQ(embedded, kBigFrames) << "the big demo's frames were not all recorded";

  // 30 Hz, END_DEMO after 1 s, until 4 s after the task was stored (the other shard takes in
  // the directory's change within a second), at most 60 s.
  constexpr int kMaxGoodFrames = 1800;
  int good_frames = 0;
  int stored_at = kMaxGoodFrames;
  const auto start = Clock::now();
  for (; good_frames < std::min(kMaxGoodFrames, stored_at + 120); ++good_frames) {
    const auto due = start + std::chrono::microseconds(33333) * good_frames;
    while (Clock::now() < due) client.handle(1);
    for (const auto& stream : good)
      client.send_frame(stream, "g", good_frames, client::Role::kLive,
                        scene(good_frames % (3 * kStage)));
    if (good_frames == 30) client.end_demo(big_stream, "big", kBigFrames);
    if (stored && stored_at == kMaxGoodFrames) stored_at = good_frames;
  }
  const auto expected = static_cast<std::size_t>(good_frames);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while ((goals[good[0]].size() < expected || goals[good[1]].size() < expected) &&
         Clock::now() < deadline)
    client.handle(50);
  const auto longest_gap_s = [&](const std::string& stream) {
    double gap = 0;
    const std::vector<Clock::time_point>& at = goals[stream];
    for (std::size_t k = 1; k < at.size(); ++k)
      gap = std::max(gap, std::chrono::duration<double>(at[k] - at[k - 1]).count());
    return gap;
  };
  std::error_code ec;
  const std::uintmax_t big_bytes = fs::file_size(dir_ / "data" / "tasks" / "big.task", ec);
  std::printf(
      "a task of %.1f MB stored on shard 0 after %.1f s: its good stream %zu of %d goals, "
      "longest gap %.3f s; shard 1's %zu of %d, longest gap %.3f s\n",
      ec ? 0.0 : static_cast<double>(big_bytes) / 1e6, (stored_at - 30) / 30.0,
      goals[good[0]].size(), good_frames, longest_gap_s(good[0]), goals[good[1]].size(),
      good_frames, longest_gap_s(good[1]));
  ASSERT_TRUE(stored) << errors_with("storage_failed");
  for (const auto& stream : good) {
    EXPECT_EQ(goals[stream].size(), expected) << stream;
    // 30 Hz frames: a goal every 33 ms; the bound leaves room for this shared machine.
    EXPECT_LT(longest_gap_s(stream), 0.5) << stream;
  }
  // The other shard reads the big task when a stream of its own first follows it (on a worker:
  // 52 MB take seconds on this shared machine).
  const auto asked = Clock::now();
  EXPECT_EQ(client
                .follow_task(good[1], "big", client::GoalMode::kDefault,
                             client::RewardMode::kDefault, std::chrono::seconds(30))
                .task_id,
            "big");
  std::printf("shard 1 followed the big task after %.2f s\n",
              std::chrono::duration<double>(Clock::now() - asked).count());
}

// Issue 23, finding 7: 20 demos at once of 8,192-d embeddings at 230 frames/s each, within every
// per-stream limit, took uvdd from 78 MB to 3.67 GB in 50 s, then internal_error (bad_alloc)
// x143; the good stream's p99 was 5.7 s, the heartbeat's longest gap 42 s. One budget,
// --max-memory, now covers the queues, the open demos (counted 4 times: ending one copies it)
// and the loaded tasks: past half of it a new demo is refused (over_memory), past three quarters
// the open demos' frames are dropped (over_memory, recorded missing), and live frames are served
// throughout. Scaled to this machine: a budget of 128 MiB, 20 demos at 40 frames/s for 10 s
// (262 MB sent), 4 more demos begun after 5 s.
TEST_F(Hardening, ManyLargeDemosAtOnceStayWithinMaxMemoryAndLaterDemosAreRefused) {
  constexpr std::int64_t kBudget = std::int64_t{128} << 20;
  start_daemon({"--max-memory", std::to_string(kBudget), "--max-stream-rate", "100000"});
  client::Client client({kUrl, prefix_});
  record_task_and_follow(client);
  std::vector<Clock::time_point> heartbeats;
  client.on_status([&](const uvd::status_t&) { heartbeats.push_back(Clock::now()); });
  const double rss_before = daemon_rss_mib();
  constexpr int kDemos = 20;
  constexpr int kLateDemos = 4;
  constexpr int kDim = 8192;
  std::vector<float> values(kDim);
  cv::RNG rng(3);
  for (int d = 0; d < kDemos; ++d)
    client.begin_demo("big" + std::to_string(d), "demo" + std::to_string(d));
  double rss_peak = rss_before;
  int sent = 0;  // frames of each demo
  const int served = serve_good_stream(client, 300, [&](int i) {
    if (i == 150)
      for (int d = 0; d < kLateDemos; ++d)
        client.begin_demo("late" + std::to_string(d), "late" + std::to_string(d));
    // 40 frames a second per demo: 4 every 3 good frames.
    const int frames_now = (i + 1) * 4 / 3 - i * 4 / 3;
    for (int k = 0; k < frames_now; ++k, ++sent)
      for (int d = 0; d < kDemos; ++d) {
        for (int j = 0; j < kDim; j += 64) values[j] = static_cast<float>(rng.uniform(-1.0, 1.0));
        client.send_embedding("big" + std::to_string(d), "demo" + std::to_string(d), sent,
                              client::Role::kDemo, "wide-test-encoder", values);
      }
    if (i >= 150 && i % 3 == 0)
      for (int d = 0; d < kLateDemos; ++d)
        client.send_embedding("late" + std::to_string(d), "late" + std::to_string(d), (i - 150) / 3,
                              client::Role::kDemo, "wide-test-encoder", values);
    if (i % 10 == 0) rss_peak = std::max(rss_peak, daemon_rss_mib());
  });
  rss_peak = std::max(rss_peak, daemon_rss_mib());
  int frames_refused = 0;
  for (const auto& e : errors_)
    frames_refused += e.code == "over_memory" && e.text.find("frame dropped") != std::string::npos;
  std::vector<double> latencies_ms = good_latencies_ms_;
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const double p50 = latencies_ms.empty() ? -1 : latencies_ms[latencies_ms.size() / 2];
  const double p99 = latencies_ms.empty() ? -1 : latencies_ms[latencies_ms.size() * 99 / 100];
  double heartbeat_gap_s = 0;
  for (std::size_t k = 1; k < heartbeats.size(); ++k)
    heartbeat_gap_s = std::max(
        heartbeat_gap_s, std::chrono::duration<double>(heartbeats[k] - heartbeats[k - 1]).count());
  std::printf(
      "%d demos x %d frames of %d-d sent (%.0f MB): uvdd RSS %.0f -> peak %.0f MiB (max-memory "
      "%lld MiB); good stream %d of 300 goals, longest gap %.3f s, latency p50 %.1f ms p99 %.1f "
      "ms; heartbeat longest gap %.2f s; over_memory errors on frames: %d\n",
      kDemos, sent, kDim, kDemos * static_cast<double>(sent) * kDim * 4 / 1e6, rss_before, rss_peak,
      static_cast<long long>(kBudget >> 20), served, longest_good_gap_s(), p50, p99,
      heartbeat_gap_s, frames_refused);
  EXPECT_EQ(served, 300);
  EXPECT_LT(longest_good_gap_s(), 1.0);
  EXPECT_LT(p99, 250.0);
  EXPECT_LT(heartbeat_gap_s, 3.0);
  // The budget, and a slack for what it does not count (decoding, LCM's buffers, the heap's
  // fragmentation).
  EXPECT_LT(rss_peak - rss_before, static_cast<double>(kBudget >> 20) + 64.0);
  EXPECT_EQ(errors_with("internal_error"), "");
  EXPECT_GT(frames_refused, 0) << errors_with("over_memory");
  for (int d = 0; d < kLateDemos; ++d)
    EXPECT_TRUE(wait_error(client, "over_memory", "late" + std::to_string(d), "demo refused"))
        << "late" << d << errors_with("over_memory");
}

}  // namespace
}  // namespace uvd::e2e
