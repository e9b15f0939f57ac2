/// @file End to end, with real processes on real LCM (UDP multicast inside a private network
/// namespace, ttl=0): uvdd, the uvd CLI, and this test as a robot stack.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "daemon/core/goal_relay.h"
#include "daemon/core/reward.h"
#include "daemon/io/npy.h"
#include "daemon/uvdd/task_store.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/lcm_url.h"
#include "tests/e2e/e2e_fixture.h"
#include "tests/e2e/process.h"
#include "tests/fixtures/test_media.h"

namespace uvd::e2e {
namespace {

using json = nlohmann::json;

TEST_F(E2e, DemoThroughTheDaemonYieldsExactlyTheOfflineSubgoals) {
  start_daemon();
  const std::string frames = write_frames("demo", range(3 * kStage));
  const auto [rc, out] = run(cli("stream --frames " + frames +
                                 " --stream cam0 --demo demo-1 --encoding png --fps 60 --wait"));
  ASSERT_EQ(rc, 0) << out;
  const json streamed = json::parse(out);

  const std::string npy = (dir_ / "demo.npy").string();
  ASSERT_EQ(run(std::string(UVD_BIN) + " embed --quiet --frames " + frames + " --out " + npy).first,
            0);
  const auto [rc2, offline_out] =
      run(std::string(UVD_BIN) + " decompose --embeddings " + npy + " --json -");
  ASSERT_EQ(rc2, 0);
  const json offline = json::parse(offline_out);

  EXPECT_GE(offline["subgoals"].size(), 2u);
  EXPECT_EQ(streamed["subgoals"], offline["subgoals"]);
  EXPECT_EQ(streamed["budgets"], offline["budgets"]);
  EXPECT_EQ(streamed["num_frames"], offline["num_frames"]);
  EXPECT_EQ(streamed["dim"], offline["dim"]);
  EXPECT_EQ(streamed["params"], offline["params"]);
  for (const auto& [key, value] : offline.items())
    EXPECT_TRUE(streamed.contains(key)) << "uvd stream JSON lacks '" << key << "'";
  EXPECT_EQ(streamed["task_id"], "demo-1");
  EXPECT_EQ(streamed["stored"], true);
  EXPECT_TRUE(streamed["missing_frames"].empty());
}

TEST_F(E2e, LiveRewardsOverTheBusEqualTheCoreOffline) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo +
                    " --stream cam0 --demo task-l --encoding png --fps 60 --wait --json " +
                    (dir_ / "s.json").string()))
                .first,
            0);
  // A rollout slower than the demo, with a pause at the end.
  std::vector<int> ts;
  for (int t = 0; t < 3 * kStage; ++t) {
    ts.push_back(t);
    if (t % 8 == 0) ts.push_back(t);
  }
  for (int i = 0; i < 8; ++i) ts.push_back(3 * kStage - 1);
  const std::string rollout = write_frames("rollout", ts);
  const auto [rc, out] =
      run(cli("stream --frames " + rollout +
              " --stream arm --live task-l --episode r1 --encoding png --fps 30"));
  ASSERT_EQ(rc, 0) << out;
  std::vector<json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  ASSERT_EQ(lines.size(), ts.size());

  // The core, offline, on the task file the daemon wrote and the rollout embedded offline.
  const uvd::task_t record = uvdd::TaskStore::read_file(dir_ / "data" / "tasks" / "task-l.task");
  const auto task = uvdd::make_stored_task(record);
  const std::string npy = (dir_ / "rollout.npy").string();
  ASSERT_EQ(
      run(std::string(UVD_BIN) + " embed --quiet --frames " + rollout + " --out " + npy).first, 0);
  const Embeddings observations = std::get<Embeddings>(io::read_embeddings_npy(npy));
  GoalRelay relay(task->subgoals, task->budgets, RelayParams{});
  RewardShaper shaper(task->subgoals, RewardParams{});
  int switches = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const json& g = lines[i];
    ASSERT_EQ(g["frame"], static_cast<int>(i));
    const RelayStep step = relay.observe(observations.row(i).transpose());
    const RewardTerms r = shaper.step(observations.row(i).transpose(), step.goal_index);
    ASSERT_EQ(g["goal_index"], step.goal_index) << i;
    ASSERT_EQ(g["next_goal_index"], step.next_goal_index) << i;
    ASSERT_EQ(g["switched"], step.switched) << i;
    ASSERT_EQ(g["done"], step.done) << i;
    ASSERT_DOUBLE_EQ(g["distance"].get<double>(), step.distance) << i;
    ASSERT_DOUBLE_EQ(g["normalized_distance"].get<double>(), step.normalized_distance) << i;
    ASSERT_DOUBLE_EQ(g["reward"]["progress"].get<double>(), r.progress) << i;
    ASSERT_DOUBLE_EQ(g["reward"]["subgoal_bonus"].get<double>(), r.subgoal_bonus) << i;
    ASSERT_DOUBLE_EQ(g["reward"]["final_bonus"].get<double>(), r.final_bonus) << i;
    ASSERT_DOUBLE_EQ(g["reward"]["total"].get<double>(), r.total) << i;
    switches += step.switched;
  }
  EXPECT_GE(switches, 1);
}

TEST_F(E2e, KillNineAfterATaskWasAnnouncedThenRestartServesIt) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo +
                    " --stream cam0 --demo survivor --fps 60 --wait "
                    "--json " +
                    (dir_ / "s.json").string()))
                .first,
            0);
  daemon_->signal(SIGKILL);
  EXPECT_EQ(daemon_->wait(), 128 + SIGKILL);
  start_daemon();
  const auto [rc, listed] = run(cli("tasks list --json"));
  ASSERT_EQ(rc, 0);
  const json tasks = json::parse(listed);
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0]["id"], "survivor");
  const json announced = json::parse(std::ifstream(dir_ / "s.json"));
  EXPECT_EQ(tasks[0]["subgoals"], announced["subgoals"]);
  const auto [rc2, out] =
      run(cli("stream --frames " + demo + " --stream arm --live survivor --fps 30"));
  ASSERT_EQ(rc2, 0);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3 * kStage);
  EXPECT_NE(out.find("\"done\":true"), std::string::npos);
}

TEST_F(E2e, TasksAndMonitorCommandsTalkToTheDaemon) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo +
                    " --stream cam0 --demo shown --fps 60 --wait "
                    "--json " +
                    (dir_ / "s.json").string()))
                .first,
            0);
  const json announced = json::parse(std::ifstream(dir_ / "s.json"));
  const auto [rc, shown] = run(cli("tasks show shown --json"));
  ASSERT_EQ(rc, 0);
  const json task = json::parse(shown);
  EXPECT_EQ(task["subgoals"], announced["subgoals"]);
  EXPECT_EQ(task["budgets"], announced["budgets"]);
  EXPECT_EQ(task["num_frames"], 3 * kStage);

  const auto [rc_monitor, screen] = run(cli("monitor --count 1"));
  ASSERT_EQ(rc_monitor, 0);
  EXPECT_NE(screen.find("cam0"), std::string::npos) << screen;
  EXPECT_NE(screen.find("tasks 1"), std::string::npos) << screen;
  EXPECT_NE(screen.find("every stream, library"), std::string::npos) << screen;  // one daemon

  EXPECT_EQ(
      run(cli("stream --frames " + demo + " --stream cam1 --demo shown --fps 200 --wait 2>&1"))
          .first,
      2);  // the id exists: refused, never overwritten
  EXPECT_EQ(run(cli("tasks delete shown")).first, 0);
  EXPECT_FALSE(fs::exists(dir_ / "data" / "tasks" / "shown.task"));
  EXPECT_EQ(run(cli("tasks delete shown 2>&1")).first, 2);
  EXPECT_EQ(run(cli("tasks show shown 2>&1")).first, 2);
  EXPECT_EQ(json::parse(run(cli("tasks list --json")).second).size(), 0u);
  EXPECT_EQ(run(cli("stream --frames " + demo + " --stream arm --live shown 2>&1")).first, 2);
}

// What a newcomer tripped on: with no uvdd, `uvd stream --live` exited 0 after the whole video;
// a demo whose id exists was refused at BEGIN_DEMO, and every frame was still sent.
TEST_F(E2e, StreamStopsWhenNoDaemonAnswersOrTheDemoIsRefused) {
  const std::string video = write_frames("demo", range(3 * kStage));  // 4 s at 30 Hz
  using Clock = std::chrono::steady_clock;
  auto started = Clock::now();
  auto [rc, out] =
      run(cli("stream --frames " + video + " --stream arm --live t --fps 30 --timeout 1 2>&1"));
  double took_s = std::chrono::duration<double>(Clock::now() - started).count();
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("no answer from uvdd within 1000 ms to SET_TASK"), std::string::npos) << out;
  EXPECT_LT(took_s, 3.0);
  // Issue 22: a demo with no uvdd was sent whole (12 s here), then waited for its subgoals.
  started = Clock::now();
  std::tie(rc, out) = run(
      cli("stream --frames " + video + " --stream arm --demo t --fps 10 --wait --timeout 1 2>&1"));
  took_s = std::chrono::duration<double>(Clock::now() - started).count();
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("no heartbeat from uvdd within 1000 ms"), std::string::npos) << out;
  EXPECT_NE(out.find("no frame was sent"), std::string::npos) << out;
  EXPECT_LT(took_s, 6.0);

  start_daemon();
  ASSERT_EQ(run(cli("stream --frames " + video + " --stream cam0 --demo t --fps 200 --wait")).first,
            0);
  // Issue 22: an id that exists, or a bad one, printed a no_demo "send BEGIN_DEMO first" for the
  // first frames before the refusal. Now the refusal is all it prints.
  for (const auto& [id, code] : {std::pair{"t", "task_exists"}, std::pair{"../t", "bad_task_id"}}) {
    started = Clock::now();
    std::tie(rc, out) = run(
        cli("stream --frames " + video + " --stream cam1 --demo " + id + " --fps 30 --wait 2>&1"));
    took_s = std::chrono::duration<double>(Clock::now() - started).count();
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(std::string("uvdd refused the stream: ") + code), std::string::npos) << out;
    EXPECT_EQ(out.find("no_demo"), std::string::npos) << out;
    EXPECT_EQ(out.find("BEGIN_DEMO first"), std::string::npos) << out;
    EXPECT_EQ(out.find("rejected frame"), std::string::npos) << out;
    EXPECT_LT(took_s, 3.0);
  }
}

// Issue 22: `uvd stream --live nope` on a stream that followed pick-1 printed a pick-1 goal line
// before the error. Now the refusal comes first, and uvdd drops the old task.
TEST_F(E2e, StreamLiveOfAnUnknownTaskPrintsNoGoalOfTheOldOne) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(
      run(cli("stream --frames " + demo + " --stream cam0 --demo pick-1 --fps 200 --wait")).first,
      0);
  auto [rc, out] = run(cli("stream --frames " + demo + " --stream cam0 --live pick-1 --fps 200"));
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("\"task_id\":\"pick-1\""), std::string::npos) << out;
  std::tie(rc, out) =
      run(cli("stream --frames " + demo + " --stream cam0 --live nope --fps 200 2>&1"));
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("unknown_task"), std::string::npos) << out;
  EXPECT_EQ(out.find("\"task_id\":"), std::string::npos) << out;  // no goal line at all
}

// Bring your own embeddings: `uvd embed` computes them in one process, `uvd stream
// --embeddings` sends them from another; the subgoals and rewards are those of sending frames.
TEST_F(E2e, EmbeddingsFromAnotherProcessGiveTheSubgoalsAndRewardsOfItsFrames) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  std::vector<int> ts;
  for (int i = 0; i < 2 * kStage; ++i) ts.push_back((i * 3 / 2) % (3 * kStage));
  const std::string rollout = write_frames("rollout", ts);
  // uvd embed reads the PNG files; frames go as PNG so uvdd decodes the same pixels.
  for (const std::string name : {"demo", "rollout"})
    ASSERT_EQ(run(std::string(UVD_BIN) + " embed --frames " + (dir_ / name).string() + " --out " +
                  (dir_ / (name + ".npy")).string() + " --quiet")
                  .first,
              0);

  const auto record = [&](const std::string& input, const std::string& stream,
                          const std::string& id) {
    const auto [rc, out] = run(cli("stream " + input + " --stream " + stream + " --demo " + id +
                                   " --encoding png --fps 100 --wait"));
    EXPECT_EQ(rc, 0) << out;
    return json::parse(out);
  };
  const json img = record("--frames " + demo, "cam0", "img");
  const json emb = record("--embeddings " + (dir_ / "demo.npy").string(), "cam1", "emb");
  EXPECT_EQ(emb["subgoals"], img["subgoals"]);
  EXPECT_EQ(emb["budgets"], img["budgets"]);
  EXPECT_EQ(emb["encoder"]["fingerprint"], img["encoder"]["fingerprint"]);
  const auto img_task = uvdd::TaskStore::read_file(dir_ / "data" / "tasks" / "img.task");
  const auto emb_task = uvdd::TaskStore::read_file(dir_ / "data" / "tasks" / "emb.task");
  EXPECT_EQ(emb_task.embeddings, img_task.embeddings);

  const auto follow = [&](const std::string& input, const std::string& stream) {
    const fs::path file = dir_ / (stream + ".jsonl");
    const auto [rc, out] = run(cli("stream " + input + " --stream " + stream +
                                   " --live img --encoding png --fps 30 --json " + file.string()));
    EXPECT_EQ(rc, 0) << out;
    std::vector<json> goals;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) goals.push_back(json::parse(line));
    return goals;
  };
  const std::vector<json> a = follow("--frames " + rollout, "arm0");
  const std::vector<json> b = follow("--embeddings " + (dir_ / "rollout.npy").string(), "arm1");
  ASSERT_EQ(a.size(), ts.size());
  ASSERT_EQ(b.size(), ts.size());
  int switches = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i]["frame"], b[i]["frame"]);
    EXPECT_EQ(a[i]["goal_index"], b[i]["goal_index"]) << i;
    EXPECT_EQ(a[i]["distance"], b[i]["distance"]) << i;
    EXPECT_EQ(a[i]["reward"]["total"], b[i]["reward"]["total"]) << i;
    switches += a[i]["switched"].get<bool>() ? 1 : 0;
  }
  EXPECT_GT(switches, 0);  // the rollout moves through the task
}

// Scene frame t as a robot stack's MJPEG camera publishes it.
bot_core::image_t bot_core_jpeg(int t) {
  uvd::image_data_t jpeg = proto::encode(scene(t), uvd::image_data_t::ENCODING_JPEG);
  bot_core::image_t image{};
  image.utime = bus::now_utime();
  image.width = jpeg.width;
  image.height = jpeg.height;
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_MJPEG;
  image.size = jpeg.size;
  image.data = std::move(jpeg.data);
  return image;
}

TEST_F(E2e, BotCoreJpegStreamIsServedLikeNativeFrames) {
  start_daemon({"--bot-core", "CAMERA_FRONT=front"});
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo + " --stream cam0 --demo bc --fps 60 --wait --json " +
                    (dir_ / "s.json").string()))
                .first,
            0);
  client::Client client({kUrl, prefix_});
  auto camera = bus::make_lcm_bus(kUrl);  // a robot stack's own LCM publisher
  client.follow_task("front", "bc");
  std::vector<uvd::goal_t> goals;
  client.on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "front") goals.push_back(g);
  });
  const int frames = 3 * kStage;
  for (int t = 0; t < frames; ++t) {
    camera->publish("CAMERA_FRONT", bot_core_jpeg(t));
    client.handle(33);  // 30 Hz
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (goals.size() < static_cast<std::size_t>(frames) &&
         std::chrono::steady_clock::now() < deadline)
    client.handle(50);
  ASSERT_EQ(goals.size(), static_cast<std::size_t>(frames));
  EXPECT_EQ(goals.back().frame_index, frames - 1);
  EXPECT_TRUE(goals.back().done);
  EXPECT_EQ(goals.back().task_id, "bc");
}

// A lab points its existing bot_core camera at uvd without writing C++: record a demo with
// `uvd demo begin/end`, then `uvd follow` the task; refusals exit 2 naming the reason.
TEST_F(E2e, ABotCoreCameraRecordsAndFollowsATaskFromTheCommandLine) {
  start_daemon({"--bot-core", "CAMERA_FRONT=front"});
  auto camera = bus::make_lcm_bus(kUrl);  // the robot stack's own publisher
  const auto publish = [&](int t) {
    camera->publish("CAMERA_FRONT", bot_core_jpeg(t));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  };
  auto [rc, out] = run(cli("demo begin front bc"));
  ASSERT_EQ(rc, 0) << out;
  for (int t = 0; t < 3 * kStage; ++t) publish(t);
  std::tie(rc, out) = run(cli("demo end front bc --json"));
  ASSERT_EQ(rc, 0) << out;
  const json list = json::parse(out);
  EXPECT_TRUE(list["stored"].get<bool>());
  EXPECT_EQ(list["num_frames"], 3 * kStage);
  EXPECT_TRUE(list["missing_frames"].empty());

  std::tie(rc, out) = run(cli("follow front bc --goal-mode budgeted"));
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("stream 'front' follows task 'bc'"), std::string::npos) << out;
  client::Client client({kUrl, prefix_});
  std::vector<uvd::goal_t> goals;
  client.on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "front") goals.push_back(g);
  });
  for (int t = 0; t < 3 * kStage; t += 10) {
    publish(t);
    client.handle(20);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (goals.size() < 12 && std::chrono::steady_clock::now() < deadline) client.handle(50);
  ASSERT_EQ(goals.size(), 12u);
  EXPECT_EQ(goals.back().task_id, "bc");
  EXPECT_EQ(run(cli("reset front")).first, 0);

  std::tie(rc, out) = run(cli("follow front nosuch 2>&1"));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("unknown_task"), std::string::npos) << out;
  std::tie(rc, out) = run(cli("demo begin front bc 2>&1"));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("task_exists"), std::string::npos) << out;
}

TEST_F(E2e, BadInputsGetErrorsWhileAnotherStreamIsServedAtFullRate) {
  start_daemon();
  const std::string demo = write_frames("demo", range(3 * kStage));
  ASSERT_EQ(run(cli("stream --frames " + demo + " --stream cam0 --demo t --fps 60 --wait --json " +
                    (dir_ / "s.json").string()))
                .first,
            0);
  client::Client client({kUrl, prefix_});
  auto raw = bus::make_lcm_bus(kUrl);
  std::vector<uvd::error_t> errors;
  client.on_error([&](const uvd::error_t& e) { errors.push_back(e); });
  int good_goals = 0;
  client.on_goal([&](const uvd::goal_t& g) { good_goals += g.stream == "good"; });
  client.follow_task("good", "t");

  const uvd::image_data_t jpeg = proto::encode(scene(10), uvd::image_data_t::ENCODING_JPEG);
  // A live frame of stream `stream` carrying that JPEG (the bad inputs below damage it).
  const auto live_jpeg_frame = [&](const std::string& stream, int i) {
    uvd::frame_t f{};
    f.stream = stream;
    f.episode = "b";
    f.frame_index = i;
    f.role = uvd::frame_t::ROLE_LIVE;
    f.image = jpeg;
    return f;
  };
  // Each bad input with the error it must get: code, stream and a piece of the reason.
  struct BadInput {
    std::string code;
    std::string stream;
    std::string mention;
    std::function<void(int)> send;
  };
  const std::vector<BadInput> bad = {
      {"decode_failed", "bad", "jpeg: truncated",
       [&](int i) {
         uvd::frame_t f = live_jpeg_frame("bad", i);
         f.image.data.resize(f.image.data.size() / 3);
         f.image.size = static_cast<int>(f.image.data.size());
         client.send_frame(f);
       }},
      // A JPEG whose scan is random bytes (end marker kept): libjpeg only warns, and imdecode
      // used to pass the garbage on as a frame.
      {"decode_failed", "bad5", "jpeg: corrupt (",
       [&](int i) {
         uvd::frame_t f = live_jpeg_frame("bad5", i);
         std::vector<std::uint8_t>& d = f.image.data;
         for (std::size_t k = encode::testing::jpeg_scan_start(d); k + 2 < d.size(); ++k)
           d[k] = static_cast<std::uint8_t>((k * 37 + i) % 255);
         client.send_frame(f);
       }},
      {"malformed_message", "", "cannot decode a frame_t",
       [&](int) { raw->publish(client.channels().frame, uvd::error_t{}); }},
      {"unknown_task", "bad2", "no task 'missing'",
       [&](int) { EXPECT_THROW(client.follow_task("bad2", "missing"), client::ClientError); }},
      {"bad_stream", "", "stream: is empty",
       [&](int i) { client.send_frame("", "x", i, client::Role::kLive, scene(1)); }},
      {"bad_task_id", "bad3",
       "episode: ", [&](int) { client.begin_demo("bad3", "../../etc/passwd"); }},
      {"no_demo", "bad4", "BEGIN_DEMO",
       [&](int i) { client.send_frame("bad4", "nodemo", i, client::Role::kDemo, scene(1)); }},
  };
  // 3 s of the good stream at 30 Hz with a bad input every 5th frame.
  const int frames = 90;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    const auto due = start + std::chrono::microseconds(33333) * i;
    while (std::chrono::steady_clock::now() < due) client.handle(1);
    client.send_frame("good", "g", i, client::Role::kLive, scene(i % (3 * kStage)));
    if (i % 5 == 0) bad[(i / 5) % bad.size()].send(i);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (good_goals < frames && std::chrono::steady_clock::now() < deadline) client.handle(50);
  EXPECT_EQ(good_goals, frames);
  for (const BadInput& b : bad) {
    const bool seen = std::any_of(errors.begin(), errors.end(), [&](const uvd::error_t& e) {
      return e.code == b.code && e.stream == b.stream &&
             e.text.find(b.mention) != std::string::npos;
    });
    std::string got;
    for (const auto& e : errors)
      if (e.code == b.code) got += "\n  stream '" + e.stream + "': " + e.text;
    EXPECT_TRUE(seen) << "no " << b.code << " error on stream '" << b.stream << "' mentioning '"
                      << b.mention << "'; " << b.code << " errors:" << got;
  }
  for (const auto& e : errors) EXPECT_NE(e.stream, "good") << e.code << ": " << e.text;
  const uvd::status_t status = client.wait_status();
  const auto good = std::find_if(status.streams.begin(), status.streams.end(),
                                 [](const uvd::stream_status_t& s) { return s.stream == "good"; });
  ASSERT_TRUE(good != status.streams.end()) << "no status for the good stream";
  EXPECT_EQ(good->received, frames);
  EXPECT_EQ(good->dropped, 0);
  EXPECT_EQ(good->rejected, 0);
  EXPECT_GT(good->latency_p99_ms, 0.0);
}

TEST_F(E2e, SigtermFinishesQueuedWorkAndExitsZero) {
  start_daemon();
  client::Client client({kUrl, prefix_});
  std::vector<int> embedded;
  client.on_embedding([&](const uvd::embedding_t& e) { embedded.push_back(e.frame_index); });
  client.begin_demo("cam0", "cut");
  for (int t = 0; t < 60; ++t) client.send_frame("cam0", "cut", t, client::Role::kDemo, scene(t));
  // Stop once the daemon has taken in every frame (its heartbeat says so).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (bool all_in = false; !all_in && std::chrono::steady_clock::now() < deadline;) {
    for (const auto& s : client.wait_status().streams)
      all_in |= s.stream == "cam0" && s.received == 60;
  }
  daemon_->signal(SIGTERM);
  EXPECT_EQ(daemon_->wait(), 0);
  while (client.handle(200) > 0) {
  }
  EXPECT_EQ(embedded.size(), 60u);  // every frame it had received was still processed
  std::ifstream log(dir_ / "uvdd.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("not stored"), std::string::npos);  // the unfinished demo is reported
  EXPECT_NE(text.find("uvdd: stopped"), std::string::npos);
}

}  // namespace
}  // namespace uvd::e2e
