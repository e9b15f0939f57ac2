/// @file The kitchen simulator: real MuJoCo physics and EGL rendering, the scripted expert on
/// every subtask, seeded determinism, visible state changes, datasets readable back.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <type_traits>

#include "daemon/encode/frame_source.h"
#include "daemon/io/npy.h"
#include "sim/dataset_writer.h"
#include "sim/episode.h"
#include "sim/quality.h"

namespace uvd::sim {
namespace {

namespace fs = std::filesystem;

// One environment and a small renderer shared by the tests (one GL context per process).
struct Shared {
  KitchenEnv env;
  Renderer renderer{env.model(), 96, 96};
};

Shared& shared() {
  static Shared s;
  return s;
}

int changed_pixels(const cv::Mat& a, const cv::Mat& b, int threshold) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  int count = 0;
  for (int y = 0; y < diff.rows; ++y) {
    for (int x = 0; x < diff.cols; ++x) {
      const cv::Vec3b& p = diff.at<cv::Vec3b>(y, x);
      if (p[0] + p[1] + p[2] > threshold) ++count;
    }
  }
  return count;
}

TEST(KitchenScene, LoadsWithSevenPartsAndRendersWithEgl) {
  KitchenEnv& env = shared().env;
  EXPECT_EQ(env.model()->neq, kNumSubtasks);  // one grasp constraint per part
  env.reset(3);
  const cv::Mat frame = shared().renderer.render(env.model(), env.data());
  ASSERT_EQ(frame.type(), CV_8UC3);
  EXPECT_EQ(frame.cols, 96);
  EXPECT_EQ(frame.rows, 96);
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "the frame is nearly uniform";
  EXPECT_FALSE(shared().renderer.gl_renderer().empty());
  for (bool done : env.completed()) EXPECT_FALSE(done) << "a part starts complete";
}

TEST(KitchenScene, CustomImageSize) {
  KitchenEnv env;
  Renderer renderer(env.model(), 160, 120);
  const cv::Mat frame = renderer.render(env.model(), env.data());
  EXPECT_EQ(frame.cols, 160);
  EXPECT_EQ(frame.rows, 120);
  EXPECT_THROW(Renderer(env.model(), 0, 10), std::invalid_argument);
  EXPECT_THROW(Renderer(env.model(), 64, 64, "no_such_camera"), std::invalid_argument);
}

TEST(KitchenScene, SeedDeterminesInitialStateAndEpisode) {
  KitchenEnv a, b;
  a.reset(11);
  b.reset(11);
  EXPECT_EQ(a.qpos(), b.qpos());
  b.reset(12);
  EXPECT_NE(a.qpos(), b.qpos());
  EXPECT_GT((a.ee_position() - b.ee_position()).norm(), 1e-4);

  ScriptedExpert ea({Subtask::kMicrowave}, 5), eb({Subtask::kMicrowave}, 5);
  b.reset(11);
  for (int t = 0; t < 40; ++t) {
    const Action xa = ea.act(a), xb = eb.act(b);
    ASSERT_EQ(xa.to_array(), xb.to_array()) << "step " << t;
    a.step(xa);
    b.step(xb);
  }
  EXPECT_EQ(a.qpos(), b.qpos());
}

TEST(KitchenScene, MovedEnvironmentKeepsItsModelAndState) {
  static_assert(!std::is_copy_constructible_v<KitchenEnv>);
  static_assert(std::is_nothrow_move_constructible_v<KitchenEnv>);
  static_assert(std::is_nothrow_move_assignable_v<KitchenEnv>);
  const Action push{Eigen::Vector3d(0.02, 0.01, -0.01), 1.0};
  KitchenEnv reference, a;
  reference.reset(5);
  a.reset(5);
  reference.step(push);
  a.step(push);

  KitchenEnv b(std::move(a));
  EXPECT_EQ(b.qpos(), reference.qpos());
  reference.step(push);
  b.step(push);
  EXPECT_EQ(b.qpos(), reference.qpos());

  KitchenEnv c;  // its own model and data are freed by the assignment
  c = std::move(b);
  reference.step(push);
  c.step(push);
  EXPECT_EQ(c.qpos(), reference.qpos());
  EXPECT_EQ(c.steps(), reference.steps());
  EXPECT_TRUE(c.proprio() == reference.proprio());
}

// Each named entry of proprio() and object_state() holds the value its name says.
TEST(KitchenScene, ProprioAndObjectStateEntriesAreTheNamedValues) {
  KitchenEnv env;
  env.reset(4);
  for (int i = 0; i < 8; ++i) env.step(Action{Eigen::Vector3d(0.03, -0.02, 0.02), 1.0});
  const mjModel* model = env.model();
  const mjData* data = env.data();
  const auto qpos_of = [&](const char* joint, int k = 0) {
    return static_cast<float>(
        data->qpos[model->jnt_qposadr[mj_name2id(model, mjOBJ_JOINT, joint)] + k]);
  };
  const auto qvel_of = [&](const char* joint) {
    return static_cast<float>(data->qvel[model->jnt_dofadr[mj_name2id(model, mjOBJ_JOINT, joint)]]);
  };
  const auto entry = [](const std::vector<std::string>& names, const Eigen::VectorXf& values,
                        const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      ADD_FAILURE() << "no entry '" << name << "'";
      return std::nanf("");
    }
    return values[it - names.begin()];
  };

  const Eigen::VectorXf p = env.proprio();
  const auto& pf = proprio_fields();
  ASSERT_EQ(p.size(), static_cast<Eigen::Index>(pf.size()));
  const Eigen::Vector3d ee = env.ee_position();
  EXPECT_EQ(entry(pf, p, "ee_x"), static_cast<float>(ee.x()));
  EXPECT_EQ(entry(pf, p, "ee_y"), static_cast<float>(ee.y()));
  EXPECT_EQ(entry(pf, p, "ee_z"), static_cast<float>(ee.z()));
  EXPECT_EQ(entry(pf, p, "ee_vx"), qvel_of("robot_x"));
  EXPECT_EQ(entry(pf, p, "ee_vy"), qvel_of("robot_y"));
  EXPECT_EQ(entry(pf, p, "ee_vz"), qvel_of("robot_z"));
  EXPECT_NE(qvel_of("robot_x"), 0.0f) << "the test needs a moving end-effector";
  EXPECT_EQ(entry(pf, p, "finger_l"), qpos_of("finger_l"));
  EXPECT_EQ(entry(pf, p, "finger_r"), qpos_of("finger_r"));

  const Eigen::VectorXf s = env.object_state();
  const auto& sf = object_state_fields();
  ASSERT_EQ(s.size(), static_cast<Eigen::Index>(sf.size()));
  const std::vector<std::pair<std::string, Subtask>> parts = {
      {"microwave", Subtask::kMicrowave},        {"knob_bottom", Subtask::kBottomBurner},
      {"knob_top", Subtask::kTopBurner},         {"light_switch", Subtask::kLightSwitch},
      {"slide_cabinet", Subtask::kSlideCabinet}, {"hinge_cabinet", Subtask::kHingeCabinet}};
  for (const auto& [name, subtask] : parts) {
    EXPECT_EQ(entry(sf, s, name), static_cast<float>(env.part_value(subtask))) << name;
  }
  const char* kettle[] = {"kettle_x",  "kettle_y",  "kettle_z", "kettle_qw",
                          "kettle_qx", "kettle_qy", "kettle_qz"};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(entry(sf, s, kettle[k]), qpos_of("kettle", k)) << kettle[k];
}

TEST(KitchenScene, ActionIsClippedAndValidated) {
  KitchenEnv env;
  env.reset(0);
  const Eigen::Vector3d before = env.ee_position();
  for (int i = 0; i < 5; ++i) env.step(Action{Eigen::Vector3d(1.0, 0, 0), -1});
  EXPECT_LT(env.ee_position().x() - before.x(), 5 * KitchenEnv::kMaxDisplacement + 0.01);
  EXPECT_GT(env.ee_position().x() - before.x(), 0.05);
  const float bad[4] = {0, std::nanf(""), 0, 0};
  try {
    Action::from_array(bad);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action.dy"), std::string::npos) << e.what();
  }
}

class EachSubtask : public ::testing::TestWithParam<int> {};

TEST_P(EachSubtask, ExpertCompletesItAndOnlyIt) {
  const Subtask subtask = kAllSubtasks[GetParam()];
  EpisodeSpec spec;
  spec.order = {subtask};
  spec.seed = 100 + GetParam();
  const Episode episode = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(episode.success()) << subtask_name(subtask) << " not completed";
  EXPECT_TRUE(episode.failed.empty());
  const int done_at = *episode.completion_steps[0];
  EXPECT_GT(done_at, 5);
  EXPECT_LE(done_at, episode.size() - 1);
  const auto done = shared().env.completed();
  for (int i = 0; i < kNumSubtasks; ++i) {
    EXPECT_EQ(done[i], i == GetParam()) << subtask_name(kAllSubtasks[i]);
  }
  // The part visibly changed between the first frame and the completion frame.
  EXPECT_GT(changed_pixels(episode.frames.front(), episode.frames[done_at], 60), 20);
}

INSTANTIATE_TEST_SUITE_P(Kitchen, EachSubtask, ::testing::Range(0, kNumSubtasks),
                         [](const auto& info) { return subtask_name(kAllSubtasks[info.param]); });

TEST(ScriptedExpert, AllSevenInOneLongEpisode) {
  EpisodeSpec spec;
  spec.order = parse_task_order(
      "hinge_cabinet,kettle,top_burner,slide_cabinet,light_switch,microwave,bottom_burner");
  spec.seed = 42;
  spec.max_steps = 1500;
  const Episode episode = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(episode.success());
  const std::vector<int> frames = episode.completion_frames();
  ASSERT_EQ(frames.size(), 7u);
  for (std::size_t k = 1; k < frames.size(); ++k) EXPECT_GT(frames[k], frames[k - 1]);
}

// Durations of the subtasks of an episode: completion frame minus the previous one.
std::vector<double> subtask_durations(const Episode& episode) {
  std::vector<double> durations;
  int previous = 0;
  for (int frame : episode.completion_frames()) {
    durations.push_back(frame - previous);
    previous = frame;
  }
  return durations;
}

// Mean subtask duration over the episodes.
double mean_duration(const std::vector<Episode>& episodes) {
  double sum = 0;
  int count = 0;
  for (const Episode& e : episodes) {
    for (double d : subtask_durations(e)) {
      sum += d;
      ++count;
    }
  }
  return sum / count;
}

TEST(ScriptedExpert, HumanTimingAddsPausesDeterministicallyAndStillSucceeds) {
  EXPECT_EQ(parse_expert_timing("human", "--timing"), ExpertTiming::kHuman);
  EXPECT_THROW(parse_expert_timing("fast", "--timing"), std::invalid_argument);
  std::vector<Episode> regular, human;
  const std::vector<Subtask> order = parse_task_order("light_switch,microwave");
  for (std::uint64_t seed = 300; seed < 308; ++seed) {
    EpisodeSpec spec;
    spec.order = order;
    spec.seed = seed;
    spec.max_steps = 600;
    regular.push_back(run_expert_episode(shared().env, shared().renderer, spec));
    spec.expert = ExpertParams::with_timing(ExpertTiming::kHuman);
    human.push_back(run_expert_episode(shared().env, shared().renderer, spec));
    ASSERT_TRUE(regular.back().success()) << "regular, seed " << seed;
    ASSERT_TRUE(human.back().success()) << "human, seed " << seed;
  }
  // Same seed, same human-timed demonstration.
  EpisodeSpec again;
  again.order = order;
  again.seed = 300;
  again.max_steps = 600;
  again.expert = ExpertParams::with_timing(ExpertTiming::kHuman);
  const Episode repeat = run_expert_episode(shared().env, shared().renderer, again);
  ASSERT_EQ(repeat.size(), human.front().size());
  EXPECT_TRUE((repeat.actions.array() == human.front().actions.array()).all());
  // Pauses before and after subtasks (0-20 steps each) and hesitations lengthen every subtask
  // by about 20 steps on average over the regular expert's 0-2 step pause.
  const double regular_mean = mean_duration(regular), human_mean = mean_duration(human);
  std::printf("mean subtask duration: regular %.1f, human %.1f steps\n", regular_mean, human_mean);
  EXPECT_GT(human_mean, regular_mean + 10);
}

TEST(KitchenScene, LampAndBurnerLightUpInTheFrame) {
  KitchenEnv& env = shared().env;
  env.reset(9);
  const cv::Mat off = shared().renderer.render(env.model(), env.data());
  std::vector<double> qpos = env.qpos();
  const int sw = env.model()->jnt_qposadr[mj_name2id(env.model(), mjOBJ_JOINT, "light_switch")];
  qpos[sw] = 0.95;
  env.mirror(env.seed(), qpos, std::nullopt);
  ASSERT_TRUE(env.completed()[subtask_index(Subtask::kLightSwitch)]);
  const cv::Mat on = shared().renderer.render(env.model(), env.data());
  EXPECT_GT(changed_pixels(off, on, 150), 8) << "the lamp did not light up";
  EXPECT_GT(cv::sum(on)[0] + cv::sum(on)[1], cv::sum(off)[0] + cv::sum(off)[1]);

  const int knob = env.model()->jnt_qposadr[mj_name2id(env.model(), mjOBJ_JOINT, "knob_top")];
  qpos[knob] = 1.3;
  env.mirror(env.seed(), qpos, std::nullopt);
  const cv::Mat burner = shared().renderer.render(env.model(), env.data());
  EXPECT_GT(changed_pixels(on, burner, 120), 10) << "the burner does not glow";
}

TEST(Dataset, EpisodeFolderIsReadableBack) {
  EpisodeSpec spec;
  spec.order = {Subtask::kLightSwitch, Subtask::kMicrowave};
  spec.seed = 4;
  const Episode episode = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(episode.success());
  const fs::path dir =
      fs::temp_directory_path() / ("uvd_sim_dataset_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_episode(episode, (dir / "png").string(), VideoFormat::kPng);
  write_episode(episode, (dir / "mp4").string(), VideoFormat::kMp4);

  const auto actions =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/actions.npy").string()));
  EXPECT_EQ(actions.rows(), episode.size());
  EXPECT_EQ(actions.cols(), Action::kSize);
  EXPECT_FLOAT_EQ(actions(3, 1), episode.actions(3, 1));
  const auto proprio =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/proprio.npy").string()));
  EXPECT_EQ(proprio.rows(), episode.size());
  EXPECT_EQ(proprio.cols(), static_cast<int>(proprio_fields().size()));
  const auto objects =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/object_state.npy").string()));
  EXPECT_EQ(objects.cols(), static_cast<int>(object_state_fields().size()));

  std::ifstream meta_file(dir / "png/meta.json");
  const nlohmann::json meta = nlohmann::json::parse(meta_file);
  EXPECT_EQ(meta["task_order"], nlohmann::json({"light_switch", "microwave"}));
  EXPECT_EQ(meta["seed"], 4);
  EXPECT_EQ(meta["completion_steps"][0], *episode.completion_steps[0]);
  EXPECT_EQ(meta["num_steps"], episode.size());

  auto frames = encode::open_frames_dir((dir / "png/frames").string());
  int count = 0;
  while (auto frame = frames->next()) {
    if (count == 10) {
      EXPECT_EQ(cv::norm(frame->rgb, episode.frames[10], cv::NORM_INF), 0) << "PNG is lossless";
    }
    ++count;
  }
  EXPECT_EQ(count, episode.size());
  auto video = encode::open_video((dir / "mp4/video.mp4").string());
  count = 0;
  while (video->next()) ++count;
  EXPECT_EQ(count, episode.size());
  fs::remove_all(dir);
}

TEST(Quality, ScoresCountHitsWithinTolerance) {
  const SubgoalScore s = score_subgoals({10, 30, 52, 99}, {12, 45, 58, 99}, 5);
  EXPECT_EQ(s.ground_truth, 4);
  EXPECT_EQ(s.hits, 2);  // 12 (by 10) and 99; 45 and 58 are 7 and 6 away from 52
  EXPECT_EQ(s.subgoals, 4);
  EXPECT_EQ(s.precise, 2);  // 10 and 99; 30 is 15 away from 45, 52 is 6 away from 58
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.subgoals_per_subtask(), 1.0);
  // Two subgoals near one completion: one hit, both precise.
  const SubgoalScore crowded = score_subgoals({40, 44}, {42, 80}, 5);
  EXPECT_EQ(crowded.hits, 1);
  EXPECT_EQ(crowded.precise, 2);
  const SubgoalScore none = score_subgoals({}, {}, 5);
  EXPECT_DOUBLE_EQ(none.recall(), 0.0);
  EXPECT_DOUBLE_EQ(none.precision(), 0.0);
}

TEST(Subtasks, OrdersParseAndPermute) {
  EXPECT_EQ(all_orders(default_task_set()).size(), 24u);
  EXPECT_EQ(format_task_order(parse_task_order("kettle, microwave")), "kettle,microwave");
  EXPECT_THROW(parse_task_order("kettle,kettle"), std::invalid_argument);
  EXPECT_THROW(parse_task_order("oven"), std::invalid_argument);
  EXPECT_THROW(parse_task_order(""), std::invalid_argument);
  EXPECT_EQ(default_episode_id({Subtask::kMicrowave, Subtask::kKettle}, 3), "kitchen-mw-kt-s3");
}

}  // namespace
}  // namespace uvd::sim
