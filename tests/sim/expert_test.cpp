/// @file The scripted expert and a recorded episode (run_expert_episode): each subtask, all seven,
/// human timing.

#include "sim/expert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/episode.h"
#include "tests/sim/sim_fixture.h"

namespace uvd::sim {
namespace {

using testing::changed_pixels;
using testing::shared;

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

TEST(ScriptedExpert, PartsDoneAtStartShowDoneAndTheExpertDoesTheRest) {
  EpisodeSpec spec;
  spec.order = {Subtask::kLightSwitch};
  spec.seed = 77;
  spec.done_at_start = {Subtask::kMicrowave, Subtask::kKettle, Subtask::kBottomBurner};
  const Episode episode = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(episode.success()) << "light switch not completed";
  const auto done = shared().env.completed();
  for (int i = 0; i < kNumSubtasks; ++i) {
    const bool expected = i == subtask_index(Subtask::kLightSwitch) ||
                          i == subtask_index(Subtask::kMicrowave) ||
                          i == subtask_index(Subtask::kKettle) ||
                          i == subtask_index(Subtask::kBottomBurner);
    EXPECT_EQ(done[i], expected) << subtask_name(kAllSubtasks[i]);
  }
  // Done before the first frame, and visibly so: the first frame differs from a plain reset's.
  for (Subtask s : spec.done_at_start) {
    EXPECT_EQ(shared().env.completion_steps()[subtask_index(s)], 0) << subtask_name(s);
  }
  EpisodeSpec plain = spec;
  plain.done_at_start.clear();
  const Episode plain_episode = run_expert_episode(shared().env, shared().renderer, plain);
  EXPECT_GT(changed_pixels(episode.frames.front(), plain_episode.frames.front(), 60), 200);
}

TEST(ScriptedExpert, OffCameraSubtasksAreDoneBeforeTheFirstFrame) {
  EpisodeSpec spec;
  spec.order = {Subtask::kMicrowave, Subtask::kLightSwitch};
  spec.seed = 78;
  const Episode both = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(both.success());
  spec.off_camera = 1;
  const Episode last = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_EQ(last.order, std::vector<Subtask>{Subtask::kLightSwitch});
  ASSERT_TRUE(last.success()) << "light switch not completed";
  EXPECT_TRUE(shared().env.completed()[subtask_index(Subtask::kMicrowave)]);
  // The recording starts where the expert starts the light switch: the microwave's frames and
  // its completion are not in it, and the light switch completes at the same step, shifted.
  const int microwave_done = *both.completion_steps[0];
  EXPECT_LT(last.size(), both.size() - microwave_done);
  EXPECT_EQ(*last.completion_steps[0], *both.completion_steps[1] - (both.size() - last.size()));
  EXPECT_GT(changed_pixels(both.frames.front(), last.frames.front(), 60), 200);
  spec.off_camera = 2;
  EXPECT_THROW(run_expert_episode(shared().env, shared().renderer, spec), std::invalid_argument);
}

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

}  // namespace
}  // namespace uvd::sim
