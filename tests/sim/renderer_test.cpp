/// @file The EGL renderer of the kitchen: image size, camera, and what the frames show.

#include "sim/renderer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <stdexcept>

#include "tests/sim/sim_fixture.h"

namespace uvd::sim {
namespace {

using testing::changed_pixels;
using testing::shared;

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

}  // namespace
}  // namespace uvd::sim
