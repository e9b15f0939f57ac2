/// @file The training set's levers: idle steps left out of the samples (still goals), the frames
/// where the gripper closes drawn more often or labelled earlier, and the trainer's fixed PCA input
/// projection (real libtorch).

#include "clients/policy/training_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "clients/policy/trainer.h"

namespace uvd::policy {
namespace {

// T frames whose actions move 1 cm per step, except frames 10..19 (still) and frame 30 (still,
// but the gripper closes there).
EmbeddedEpisode demo_with_pause(int frames, int dim) {
  EmbeddedEpisode demo;
  demo.folder = "paused";
  demo.order = {"microwave"};
  demo.embeddings = Embeddings::Zero(frames, dim);
  demo.actions = FrameMatrix::Zero(frames, 4);
  demo.proprio = FrameMatrix::Zero(frames, 3);
  for (int t = 0; t < frames; ++t) {
    const bool still = (t >= 10 && t < 20) || t == 30;
    demo.actions(t, 0) = still ? 0.0005f : 0.01f;
    demo.actions(t, 3) = t >= 30 ? 1.0f : -1.0f;
    for (int d = 0; d < dim; ++d)
      demo.embeddings(t, d) = static_cast<float>(std::sin(0.1 * t * (d + 1)));
  }
  demo.completions = {frames - 1};
  return demo;
}

TEST(TrainingSet, IdleStepsAreLeftOutOfTheSamplesButStayGoals) {
  const std::vector<EmbeddedEpisode> demos = {demo_with_pause(40, 4), demo_with_pause(40, 4)};
  TrainingSet set = make_training_set(demos, parse_label_method("final", "--labels"), {}, 0);
  ASSERT_EQ(set.size(), 80);
  EXPECT_EQ(drop_idle_samples(set, demos, 0.0), 0);
  EXPECT_TRUE(set.samples.empty());
  EXPECT_EQ(set.sample_count(), 80);

  EXPECT_EQ(drop_idle_samples(set, demos, 0.001), 20);  // 10 still steps per demo
  EXPECT_EQ(set.sample_count(), 60);
  const std::set<int> kept(set.samples.begin(), set.samples.end());
  for (int offset : {0, 40}) {
    for (int t = 10; t < 20; ++t) EXPECT_EQ(kept.count(offset + t), 0u) << offset + t;
    EXPECT_EQ(kept.count(offset + 30), 1u);  // still, but the gripper closed: kept
    EXPECT_EQ(kept.count(offset + 9), 1u);
  }
  // The goals still point at the demos' last frames, left out or not.
  EXPECT_EQ(set.goal[15], 39);
  EXPECT_EQ(set.goal[55], 79);
}

TEST(TrainingSet, FramesWhereTheGripperClosesAreDrawnWeightTimesAsOften) {
  std::vector<EmbeddedEpisode> demos = {demo_with_pause(40, 4), demo_with_pause(40, 4)};
  // The second demo lets go at frame 35: a release, not a grasp.
  for (int t = 35; t < 40; ++t) demos[1].actions(t, 3) = -1.0f;
  TrainingSet set = make_training_set(demos, parse_label_method("final", "--labels"), {}, 0);
  // Weight 1: the grasp frames (30 and 70) are found, nothing is added.
  EXPECT_EQ(weight_grasp_frames(set, demos, 1), 2);
  EXPECT_EQ(set.sample_count(), 80);
  // After the idle steps are left out, the grasp frames are drawn 5 times as often; a left-out
  // frame stays out; the release (75) and frame 40 (the second demo's first, after the first
  // demo's closed gripper) are no grasps.
  set = make_training_set(demos, parse_label_method("final", "--labels"), {}, 0);
  drop_idle_samples(set, demos, 0.001);
  EXPECT_EQ(weight_grasp_frames(set, demos, 5), 2);
  EXPECT_EQ(set.sample_count(), 60 + 2 * 4);
  const auto draws = [&](int row) {
    return std::count(set.samples.begin(), set.samples.end(), row);
  };
  EXPECT_EQ(draws(30), 5);
  EXPECT_EQ(draws(70), 5);
  EXPECT_EQ(draws(75), 1);
  EXPECT_EQ(draws(40), 1);
  EXPECT_EQ(draws(15), 0);
}

TEST(TrainingSet, GraspsAreLabelledLeadFramesEarlierWithinTheirDemo) {
  std::vector<EmbeddedEpisode> demos = {demo_with_pause(40, 4), demo_with_pause(40, 4)};
  // The first demo lets go at 36. The second closes at 1 for one frame (its lead must not reach
  // back into the first demo), and lets go at 35 and closes again at 38 (that lead stops at 34,
  // closed already).
  for (int t = 36; t < 40; ++t) demos[0].actions(t, 3) = -1.0f;
  demos[1].actions(1, 3) = 1.0f;
  for (int t = 35; t < 38; ++t) demos[1].actions(t, 3) = -1.0f;
  TrainingSet set = make_training_set(demos, parse_label_method("final", "--labels"), {}, 0);
  EXPECT_EQ(lead_grasp_labels(set, demos, 0), 0);
  EXPECT_EQ(set.actions(29, 3), -1.0f);
  EXPECT_EQ(lead_grasp_labels(set, demos, 4), 4 + 1 + 4 + 3);
  const auto closed = [&](int row) { return set.actions(row, 3) > 0; };
  for (int row = 26; row < 30; ++row) EXPECT_TRUE(closed(row)) << row;
  EXPECT_FALSE(closed(25));
  EXPECT_TRUE(closed(40));
  for (int row = 36; row < 40; ++row) EXPECT_FALSE(closed(row)) << row << ": across demos";
  for (int row = 66; row < 70; ++row) EXPECT_TRUE(closed(row)) << row;
  EXPECT_FALSE(closed(65));
  for (int row = 75; row < 78; ++row) EXPECT_TRUE(closed(row)) << row;
  EXPECT_EQ(set.actions(26, 0), 0.01f) << "only the gripper entry changes";
  // The grasp frames weight_grasp_frames finds are the new, earlier ones.
  // 26 and 66: 40 is a demo's first frame, and 75 follows the closed 74 now.
  EXPECT_EQ(weight_grasp_frames(set, demos, 3), 2);
  EXPECT_EQ(std::count(set.samples.begin(), set.samples.end(), 26), 3);
  EXPECT_EQ(std::count(set.samples.begin(), set.samples.end(), 30), 1);
}

TEST(Trainer, APolicyWithAnInputProjectionTrainsOnSamplesOnlyAndKeepsItsShape) {
  std::vector<EmbeddedEpisode> demos = {demo_with_pause(40, 16), demo_with_pause(40, 16)};
  // Frames 10..19 of each demo move backwards; they are left out of the samples, so a policy
  // trained on the samples alone moves forwards there too.
  for (EmbeddedEpisode& d : demos)
    for (int t = 10; t < 20; ++t) d.actions(t, 0) = -0.01f;
  TrainingSet set = make_training_set(demos, parse_label_method("final", "--labels"), {}, 0);
  for (int row = 0; row < set.size(); ++row)
    if (row % 40 < 10 || row % 40 >= 20) set.samples.push_back(row);
  PolicyDims dims{16, 3, 4, 4};
  Policy projected(dims, 0);
  Policy full(PolicyDims{16, 3, 4, 0}, 0);
  EXPECT_LT(projected.parameter_count(), full.parameter_count());
  TrainOptions options;
  options.steps = 200;
  options.batch_size = 32;
  options.learning_rate = 1e-3;
  const TrainResult result = train_policy(projected, set, options);
  EXPECT_LT(result.losses.back(), 0.5 * result.losses.front());
  const Eigen::VectorXf a =
      projected.act(demos[0].embeddings.row(15).transpose(),
                    demos[0].embeddings.row(39).transpose(), demos[0].proprio.row(15).transpose());
  EXPECT_GT(a(0), 0.0f) << "trained on the left-out rows";
  // The projection is part of the weights on disk.
  const std::string file = ::testing::TempDir() + "projected_policy.pt";
  projected.save(file);
  Policy loaded(dims, 1);
  loaded.load(file);
  const Eigen::VectorXf b =
      loaded.act(demos[0].embeddings.row(15).transpose(), demos[0].embeddings.row(39).transpose(),
                 demos[0].proprio.row(15).transpose());
  EXPECT_TRUE(a.isApprox(b, 1e-6f)) << a.transpose() << " vs " << b.transpose();
  EXPECT_THROW(Policy(PolicyDims{16, 3, 4, 17}, 0), std::invalid_argument);
  set.samples = {0, 80};
  EXPECT_THROW(train_policy(projected, set, options), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::policy
