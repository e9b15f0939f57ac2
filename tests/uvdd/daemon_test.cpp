/// @file uvdd in-process over memq://: demos become the core's subgoals and persistent tasks,
/// live frames get the core's goals and rewards, bot_core images are served like native
/// frames, and every bad input gets an error while other streams keep being served.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "daemon/core/decompose.h"
#include "daemon/core/goal_relay.h"
#include "daemon/core/reward.h"
#include "daemon/encode/pixel_encoder.h"
#include "proto_lcm/image_codec.h"
#include "tests/fixtures/daemon_harness.h"
#include "tests/fixtures/test_media.h"

namespace uvd::uvdd {
namespace {

using testing::Harness;

constexpr int kStage = 40;  // frames per stage of the test scene (3 stages)

cv::Mat scene(int t) { return encode::testing::scene_frame(t, kStage, 160, 120); }

Embeddings embed_scene(encode::Encoder& encoder, const std::vector<int>& ts) {
  std::vector<cv::Mat> images;
  for (int t : ts) {
    // What the daemon decodes: the PNG the client sends, decoded again.
    images.push_back(proto::decode(proto::encode(scene(t), uvd::image_data_t::ENCODING_PNG)));
  }
  return encoder.encode(images);
}

std::vector<int> range(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

uvd::subgoals_t record_demo(Harness& h, const std::string& stream, const std::string& episode,
                            int frames = 3 * kStage) {
  h.client->begin_demo(stream, episode);
  for (int t = 0; t < frames; ++t)
    h.client->send_frame(stream, episode, t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  h.client->end_demo(stream, episode, frames);
  return h.client->wait_final_subgoals(stream, episode, std::chrono::seconds(30));
}

TEST(Daemon, DemoSubgoalsEqualTheOfflineDecompositionAndTheTaskPersists) {
  Harness h("demo", [](Config& c) { c.provisional_interval = 0.001; });
  std::vector<uvd::subgoals_t> provisional;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) {
    if (!s.is_final) provisional.push_back(s);
  });
  const uvd::subgoals_t s = record_demo(h, "cam0", "demo-1");

  const Embeddings offline = embed_scene(*h.encoder, range(3 * kStage));
  const std::vector<int> expected = decompose(offline, DecomposeParams{});
  ASSERT_GE(expected.size(), 2u);
  EXPECT_EQ(s.subgoals, expected);
  EXPECT_EQ(s.budgets, budgets(expected));
  EXPECT_EQ(s.num_frames, 3 * kStage);
  EXPECT_EQ(s.num_missing, 0);
  EXPECT_TRUE(s.stored);
  EXPECT_TRUE(s.is_final);
  EXPECT_EQ(s.encoder, h.encoder->fingerprint());
  ASSERT_EQ(s.thumbnails.size(), expected.size());
  const cv::Mat thumb = proto::decode(s.thumbnails[0]);
  EXPECT_EQ(std::max(thumb.cols, thumb.rows), h.config.thumbnail_size);
  for (std::size_t k = 0; k < expected.size(); ++k)
    for (int j = 0; j < offline.cols(); ++j)
      ASSERT_FLOAT_EQ(s.embeddings[k][j], offline(expected[k], j));

  // Provisional lists came while the demo ran, each the decomposition of a prefix.
  ASSERT_GE(provisional.size(), 2u);
  EXPECT_LT(provisional.front().num_frames, 3 * kStage);
  for (const uvd::subgoals_t& p : provisional)
    EXPECT_EQ(p.subgoals, decompose(offline.topRows(p.num_frames), DecomposeParams{}));

  // The task is on disk; a fresh store (a restarted daemon) has it.
  TaskStore reopened(h.dir);
  const auto task = reopened.get("demo-1");
  ASSERT_NE(task, nullptr);
  EXPECT_EQ(task->record.subgoals, expected);
  EXPECT_EQ(task->frames, offline);
  EXPECT_EQ(task->labels, relabel(expected, 3 * kStage));
}

// Runs the core offline exactly as the daemon should, for comparison.
struct Offline {
  GoalRelay relay;
  RewardShaper shaper;
};

// END_DEMO is idempotent: a repeat is answered with the stored list, but repeats that arrived
// before the list was published (sent while the daemon was still working) crossed it on the
// way and are not answered again: a long list would otherwise go out once per repeat.
TEST(Daemon, RepeatedEndDemoIsAnsweredOnceAfterTheListNotOncePerRepeat) {
  Harness h("end_repeats", [](Config& c) { c.provisional_interval = 0; });
  int finals = 0;
  h.client->on_subgoals([&](const uvd::subgoals_t& s) { finals += s.is_final ? 1 : 0; });
  h.client->begin_demo("cam0", "d");
  for (int t = 0; t < 3 * kStage; ++t)
    h.client->send_frame("cam0", "d", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  // Queued behind the demo's frames: all three arrive before the list exists.
  for (int k = 0; k < 3; ++k) h.client->end_demo("cam0", "d", 3 * kStage);
  ASSERT_TRUE(h.pump_until([&] { return finals > 0; }));
  h.pump_until([] { return false; }, 0.5);
  EXPECT_EQ(finals, 1);
  // One sent after the list came is answered, from the stored task.
  h.client->end_demo("cam0", "d", 3 * kStage);
  ASSERT_TRUE(h.pump_until([&] { return finals == 2; }));
  EXPECT_TRUE(h.errors.empty()) << h.errors.front().code << ": " << h.errors.front().text;
}

TEST(Daemon, LiveGoalsAndRewardsEqualTheCoreOffline) {
  Harness h("live");
  record_demo(h, "cam0", "task-a");
  const auto task = h.store->get("task-a");
  ASSERT_NE(task, nullptr);

  // A rollout that is not the demo: slower (every 10th frame twice), then a pause at the end.
  std::vector<int> rollout;
  for (int t = 0; t < 3 * kStage; ++t) {
    rollout.push_back(t);
    if (t % 10 == 0) rollout.push_back(t);
  }
  for (int i = 0; i < 6; ++i) rollout.push_back(3 * kStage - 1);
  const Embeddings observations = embed_scene(*h.encoder, rollout);

  struct Mode {
    client::GoalMode goal;
    client::RewardMode reward;
    RelayMode relay_mode;
    bool final_only;
  };
  for (const Mode mode :
       {Mode{client::GoalMode::kBudgeted, client::RewardMode::kUvd, RelayMode::kBudgeted, false},
        Mode{client::GoalMode::kDistance, client::RewardMode::kFinalGoal, RelayMode::kDistance,
             true}}) {
    const std::string stream = "robot" + std::to_string(static_cast<int>(mode.goal));
    h.client->follow_task(stream, "task-a", mode.goal, mode.reward);
    RelayParams relay;
    relay.mode = mode.relay_mode;
    RewardParams reward;
    reward.final_goal_only = mode.final_only;
    Offline offline{GoalRelay(task->subgoals, task->budgets, relay),
                    RewardShaper(task->subgoals, reward)};
    int switches = 0;
    for (std::size_t i = 0; i < rollout.size(); ++i) {
      h.client->send_frame(stream, "rollout-1", static_cast<int>(i), client::Role::kLive,
                           scene(rollout[i]), client::Encoding::kPng);
      const uvd::goal_t g = h.client->wait_goal(stream, "rollout-1", static_cast<int>(i));
      const RelayStep step = offline.relay.observe(observations.row(i).transpose());
      const RewardTerms terms =
          offline.shaper.step(observations.row(i).transpose(), step.goal_index);
      ASSERT_EQ(g.goal_index, step.goal_index) << "frame " << i;
      ASSERT_EQ(g.next_goal_index, step.next_goal_index) << "frame " << i;
      ASSERT_EQ(g.num_goals, task->subgoals.rows());
      ASSERT_EQ(g.goal_frame, task->record.subgoals[step.goal_index]);
      ASSERT_EQ(g.next_goal_frame, step.next_goal_index < task->subgoals.rows()
                                       ? task->record.subgoals[step.next_goal_index]
                                       : -1);
      ASSERT_DOUBLE_EQ(g.distance, step.distance);
      ASSERT_DOUBLE_EQ(g.normalized_distance, step.normalized_distance);
      ASSERT_EQ(g.switched != 0, step.switched);
      ASSERT_EQ(g.forced != 0, step.forced);
      ASSERT_EQ(g.done != 0, step.done);
      ASSERT_DOUBLE_EQ(g.reward.progress, terms.progress);
      ASSERT_DOUBLE_EQ(g.reward.subgoal_bonus, terms.subgoal_bonus);
      ASSERT_DOUBLE_EQ(g.reward.final_bonus, terms.final_bonus);
      ASSERT_DOUBLE_EQ(g.reward.total, terms.total);
      ASSERT_DOUBLE_EQ(g.reward.final_normalized_distance, terms.final_normalized_distance);
      switches += step.switched;
    }
    EXPECT_GE(switches, 1);  // the comparison exercised goal switching
  }
  EXPECT_TRUE(h.errors.empty()) << h.errors.front().code << ": " << h.errors.front().text;
}

TEST(Daemon, NearestModeGivesTheSubgoalOfTheNearestDemoFrame) {
  Harness h("nearest");
  const uvd::subgoals_t s = record_demo(h, "cam0", "task-n");
  h.client->follow_task("arm", "task-n", client::GoalMode::kNearest);
  const std::vector<int> labels = relabel(s.subgoals, s.num_frames);
  for (int t : {3, 41, 82, 119}) {
    h.client->send_frame("arm", "r", t, client::Role::kLive, scene(t), client::Encoding::kPng);
    const uvd::goal_t g = h.client->wait_goal("arm", "r", t);
    // The same image is in the demo (static stretches of the scene may tie; lowest row wins).
    ASSERT_GE(g.nearest_frame, 0);
    EXPECT_LE(g.nearest_frame, t);
    EXPECT_EQ(g.goal_index, labels[g.nearest_frame]);
    EXPECT_EQ(labels[g.nearest_frame], labels[t]);
    EXPECT_EQ(g.goal_mode, uvd::control_t::GOAL_MODE_NEAREST);
  }
}

bot_core::image_t bot_core_png(int t) {
  const uvd::image_data_t png = proto::encode(scene(t), uvd::image_data_t::ENCODING_RGB8);
  bot_core::image_t image{};
  image.utime = bus::now_utime();
  image.width = png.width;
  image.height = png.height;
  image.row_stride = png.width * 3;
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
  image.data = png.data;
  image.size = static_cast<int>(png.data.size());
  return image;
}

// A bot_core camera records demos too: between BEGIN_DEMO and END_DEMO for its stream id
// (END_DEMO without a frame count), its images are the demo's frames 0, 1, ...; the task is
// the one the same frames sent natively give, and afterwards the camera is live again.
TEST(Daemon, BotCoreCameraRecordsADemoBetweenBeginAndEnd) {
  Harness h("botcore_demo", [](Config& c) { c.bot_core = {"CAMERA_LEFT=botcam"}; });
  const uvd::subgoals_t native = record_demo(h, "cam0", "native");
  h.bus->publish("CAMERA_LEFT", bot_core_png(0));  // live before the demo: not part of it
  h.client->begin_demo("botcam", "bot");
  for (int t = 0; t < 3 * kStage; ++t) {
    h.bus->publish("CAMERA_LEFT", bot_core_png(t));
    h.daemon->poll(0);
  }
  h.client->end_demo("botcam", "bot", -1);
  const uvd::subgoals_t bot = h.client->wait_final_subgoals("botcam", "bot");
  ASSERT_TRUE(bot.stored);
  EXPECT_EQ(bot.num_frames, 3 * kStage);
  EXPECT_TRUE(bot.missing_frames.empty());
  EXPECT_EQ(bot.subgoals, native.subgoals);
  EXPECT_EQ(bot.embeddings, native.embeddings);
  h.client->follow_task("botcam", "bot");
  std::optional<uvd::goal_t> goal;
  h.client->on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "botcam") goal = g;
  });
  h.bus->publish("CAMERA_LEFT", bot_core_png(3 * kStage - 1));
  ASSERT_TRUE(h.pump_until([&] { return goal.has_value(); }));
  EXPECT_EQ(goal->task_id, "bot");
  EXPECT_EQ(goal->frame_index, 1);  // live frames count on from the one before the demo
  // The only error: the live frame before the demo, which followed no task.
  ASSERT_EQ(h.errors.size(), 1u) << h.errors.back().code << ": " << h.errors.back().text;
  EXPECT_EQ(h.errors[0].code, "no_task");
  EXPECT_EQ(h.errors[0].frame_index, 0);
}

TEST(Daemon, BotCoreJpegStreamIsServedLikeNativeFrames) {
  Harness h("botcore", [](Config& c) { c.bot_core = {"CAMERA_LEFT=botcam"}; });
  record_demo(h, "cam0", "task-b");
  h.client->follow_task("botcam", "task-b");
  h.client->follow_task("native", "task-b");
  std::vector<uvd::goal_t> bot_goals;
  h.client->on_goal([&](const uvd::goal_t& g) {
    if (g.stream == "botcam") bot_goals.push_back(g);
  });
  for (int t = 0; t < 3 * kStage; t += 5) {
    const uvd::image_data_t jpeg = proto::encode(scene(t), uvd::image_data_t::ENCODING_JPEG);
    bot_core::image_t image{};
    image.utime = bus::now_utime();
    image.width = jpeg.width;
    image.height = jpeg.height;
    image.row_stride = 0;
    image.pixelformat = bot_core::image_t::PIXEL_FORMAT_MJPEG;
    image.data = jpeg.data;
    image.size = static_cast<int>(jpeg.data.size());
    image.nmetadata = 1;
    image.metadata.resize(1);
    image.metadata[0].key = "exposure";
    image.metadata[0].value = {1, 2};
    image.metadata[0].n = 2;
    h.bus->publish("CAMERA_LEFT", image);
    uvd::frame_t native{};
    native.utime = image.utime;
    native.stream = "native";
    native.episode = "";
    native.frame_index = static_cast<int>(bot_goals.size());
    native.role = uvd::frame_t::ROLE_LIVE;
    native.image = jpeg;
    h.client->send_frame(native);
    const uvd::goal_t n = h.client->wait_goal("native", "", native.frame_index);
    ASSERT_TRUE(h.pump_until(
        [&] { return bot_goals.size() == static_cast<std::size_t>(n.frame_index + 1); }));
    const uvd::goal_t& b = bot_goals.back();
    EXPECT_EQ(b.frame_index, n.frame_index);
    EXPECT_EQ(b.goal_index, n.goal_index);
    EXPECT_DOUBLE_EQ(b.distance, n.distance);
    EXPECT_DOUBLE_EQ(b.reward.total, n.reward.total);
  }
  EXPECT_EQ(bot_goals.size(), static_cast<std::size_t>((3 * kStage + 4) / 5));
}

// A task of another encoder can be followed only by embeddings of that encoder: frames uvdd
// embeds itself are refused one by one (the sender may also send that encoder's embeddings).
TEST(Daemon, TaskOfAnotherEncoderIsRefusedForFramesOfThisOne) {
  Harness h("mismatch");
  record_demo(h, "cam0", "mine");
  uvd::task_t foreign = TaskStore::read_file(h.store->directory() / "mine.task");
  foreign.id = "foreign";
  foreign.encoder = "ffffffffffffffff";
  h.store->put(foreign);
  h.client->follow_task("arm", "foreign");
  h.client->send_frame("arm", "r", 0, client::Role::kLive, scene(0), client::Encoding::kPng);
  const uvd::error_t* e = h.wait_error("encoder_mismatch");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->stream, "arm");
  EXPECT_EQ(e->frame_index, 0);
  EXPECT_NE(e->text.find("ffffffffffffffff"), std::string::npos) << e->text;
  EXPECT_NE(e->text.find(h.encoder->fingerprint()), std::string::npos) << e->text;
}

TEST(Daemon, DemoQueueOverflowIsReportedNeverSilent) {
  // One worker and room for one waiting demo frame; memq hands the daemon all frames at once.
  // Every error is published and the demo is stored however much of it is lost, so that each
  // drop can be matched with its error.
  Harness h("overflow", [](Config& c) {
    c.demo_queue = 1;
    c.workers = 1;
    c.error_burst = 1'000'000;
    c.max_missing_fraction = 1.0;
  });
  const int frames = 3 * kStage;
  h.client->begin_demo("cam0", "flood");
  for (int t = 0; t < frames; ++t)
    h.client->send_frame("cam0", "flood", t, client::Role::kDemo, scene(t));
  h.client->end_demo("cam0", "flood", frames);
  const uvd::subgoals_t s = h.client->wait_final_subgoals("cam0", "flood");
  int overflow_errors = 0;
  for (const auto& e : h.errors) overflow_errors += e.code == "demo_overflow";
  EXPECT_GT(s.num_dropped, 0);
  EXPECT_EQ(overflow_errors, s.num_dropped);
  EXPECT_EQ(s.num_missing, s.num_dropped);
  EXPECT_EQ(s.num_frames + s.num_missing, frames);
  // The last subgoal is the last frame that made it; missing ones are never passed off as seen.
  int last_received = frames - 1;
  while (std::count(s.missing_frames.begin(), s.missing_frames.end(), last_received) != 0)
    --last_received;
  EXPECT_EQ(s.subgoal_frames.back(), last_received);
  for (const int f : s.subgoal_frames)
    EXPECT_EQ(std::count(s.missing_frames.begin(), s.missing_frames.end(), f), 0);
  EXPECT_TRUE(h.wait_error("demo_incomplete") != nullptr);
  EXPECT_TRUE(s.stored);
}

// The pixel encoder, except that an image whose top-left pixel is pure red embeds to NaN. Neither
// encoder built here makes a NaN (the pixel encoder turns a flat image into zeros); an ONNX model
// with a broken weight would.
class NanOnRedEncoder : public encode::Encoder {
 public:
  NanOnRedEncoder() : Encoder(16) {}
  const std::string& name() const override { return pixel_.name(); }
  int dim() const override { return pixel_.dim(); }
  const std::string& fingerprint() const override { return pixel_.fingerprint(); }
  cv::Mat preprocess(const cv::Mat& rgb) const override {
    if (rgb.at<cv::Vec3b>(0, 0) == cv::Vec3b(255, 0, 0))
      return cv::Mat(1, dim(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    return pixel_.preprocess(rgb);
  }

 private:
  Embeddings embed_locked(const std::vector<cv::Mat>& inputs) override {
    return pixel_.embed(inputs);
  }

  encode::PixelEncoder pixel_;
};

TEST(Daemon, DemoWithANaNEmbeddingIsABadEmbeddingNotAnEmptyDemo) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("uvd_daemon_nan_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Config config = default_config();
  config.data_dir = dir.string();
  config.log_level = "warn";
  const auto bus = bus::make_lcm_bus("memq://");
  NanOnRedEncoder encoder;
  TaskStore store(dir);
  Daemon daemon(config, *bus, encoder, store);
  client::Client client(*bus, config.prefix);
  std::vector<uvd::error_t> errors;
  client.on_error([&](const uvd::error_t& e) { errors.push_back(e); });

  const int frames = 3 * kStage;
  client.begin_demo("cam0", "nan");
  for (int t = 0; t < frames; ++t) {
    cv::Mat image = scene(t);
    if (t == 50) image.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);
    client.send_frame("cam0", "nan", t, client::Role::kDemo, image, client::Encoding::kPng);
  }
  client.end_demo("cam0", "nan", frames);
  // The client's wait ends on the error (a timeout would carry no error_t).
  try {
    client.wait_final_subgoals("cam0", "nan", std::chrono::seconds(20));
    ADD_FAILURE() << "a demo with a NaN embedding was decomposed";
  } catch (const client::ClientError& e) {
    ASSERT_TRUE(e.error.has_value()) << e.what();
  }
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].code, "bad_embedding") << errors[0].text;
  EXPECT_EQ(errors[0].episode, "nan");
  EXPECT_NE(errors[0].text.find("frame 50"), std::string::npos) << errors[0].text;
  EXPECT_FALSE(store.contains("nan"));
  std::filesystem::remove_all(dir);
}

// Two daemons sharing a data directory (as --shard 0/2 and 1/2 on one bus) record a demo of the
// same id at once: both BEGIN_DEMOs are accepted (neither task exists yet), the first END_DEMO
// stores its task and the second is refused with task_exists, leaving the first task as it is
// (it was replaced, and both senders told stored=true).
TEST(Daemon, TwoDaemonsSharingADataDirectoryNeverOverwriteEachOthersTask) {
  Harness a("shared_a");
  // The second daemon: its own bus, the first one's data directory.
  const auto bus_b = bus::make_lcm_bus("memq://");
  TaskStore store_b(a.dir);
  Daemon daemon_b(a.config, *bus_b, *a.encoder, store_b);
  client::Client client_b(*bus_b, a.config.prefix);
  std::vector<uvd::error_t> errors_b;
  client_b.on_error([&](const uvd::error_t& e) { errors_b.push_back(e); });

  const int frames_a = 3 * kStage;
  const int frames_b = 2 * kStage;
  a.client->begin_demo("cam0", "same");
  client_b.begin_demo("cam1", "same");
  for (int t = 0; t < frames_a; ++t)
    a.client->send_frame("cam0", "same", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  int embedded_b = 0;
  client_b.on_embedding([&](const uvd::embedding_t&) { ++embedded_b; });
  for (int t = 0; t < frames_b; ++t)
    client_b.send_frame("cam1", "same", t, client::Role::kDemo, scene(t), client::Encoding::kPng);
  // The second demo is under way (every frame recorded) before the first one ends.
  const auto recorded_by = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (embedded_b < frames_b && std::chrono::steady_clock::now() < recorded_by) daemon_b.poll(5);
  ASSERT_EQ(embedded_b, frames_b);
  a.client->end_demo("cam0", "same", frames_a);
  ASSERT_TRUE(a.client->wait_final_subgoals("cam0", "same").stored);

  client_b.end_demo("cam1", "same", frames_b);
  std::optional<uvd::subgoals_t> final_b;
  client_b.on_subgoals([&](const uvd::subgoals_t& s) {
    if (s.is_final) final_b = s;
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!final_b && std::chrono::steady_clock::now() < deadline) {
    daemon_b.poll(5);
    a.daemon->poll(0);
  }
  ASSERT_TRUE(final_b.has_value());
  EXPECT_FALSE(final_b->stored) << "the second daemon replaced the first one's task";
  const auto refused = std::find_if(errors_b.begin(), errors_b.end(),
                                    [](const uvd::error_t& e) { return e.code == "task_exists"; });
  ASSERT_NE(refused, errors_b.end()) << "the loser got no task_exists";
  EXPECT_EQ(refused->episode, "same");
  EXPECT_NE(refused->text.find("never overwritten"), std::string::npos) << refused->text;
  // The file holds the first daemon's task, and both daemons serve that one.
  EXPECT_EQ(TaskStore(a.dir).get("same")->record.num_frames, frames_a);
  EXPECT_EQ(store_b.get("same")->record.num_frames, frames_a);
  EXPECT_EQ(a.store->get("same")->record.num_frames, frames_a);
}

TEST(Daemon, ShutdownFinishesQueuedWork) {
  Harness h("shutdown");
  std::vector<uvd::embedding_t> embeddings;
  h.client->on_embedding([&](const uvd::embedding_t& e) { embeddings.push_back(e); });
  // Demo frames are never dropped, so every one of them must be embedded before the exit.
  const int frames = 60;
  h.client->begin_demo("cam0", "late");
  for (int t = 0; t < frames; ++t)
    h.client->send_frame("cam0", "late", t, client::Role::kDemo, scene(t));
  h.daemon->poll(0);  // everything is queued now
  h.daemon->shutdown();
  while (h.bus->handle(0) > 0) {
  }
  EXPECT_EQ(embeddings.size(), static_cast<std::size_t>(frames));
}

}  // namespace
}  // namespace uvd::uvdd
