/// @file The kitchen environment: seeding, moves, named state entries, action checks.

#include "sim/kitchen_env.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/expert.h"

namespace uvd::sim {
namespace {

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

}  // namespace
}  // namespace uvd::sim
