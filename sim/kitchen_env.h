#pragma once
/// @file The kitchen environment: MuJoCo physics, end-effector control at 15 Hz, grasping,
/// seeded randomisation, proprioception, ground-truth object state and subtask completion.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "proto_lcm/sim_action.h"
#include "sim/subtask.h"

namespace uvd::sim {

/// Control rate of the environment.
inline constexpr double kControlHz = 15.0;

/// One control action: end-effector displacement (metres, world frame) plus gripper.
struct Action {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  ///< Clipped to max_displacement.
  double gripper = -1.0;  ///< > 0 closes the gripper, <= 0 opens it; clipped to [-1, 1].

  /// Number of floats in the flat form [dx, dy, dz, gripper] (the wire's, sim_action_t).
  static constexpr int kSize = proto::kActionSize;
  /// Flat form [dx, dy, dz, gripper].
  std::array<float, kSize> to_array() const;
  /// From the flat form; throws std::invalid_argument for a non-finite value.
  static Action from_array(const float* values);
  /// Holds still with the gripper as it is.
  static Action hold(double gripper) { return Action{Eigen::Vector3d::Zero(), gripper}; }
};

/// Names of the proprioception entries (in order; KitchenEnv::proprio() has one value each).
const std::vector<std::string>& proprio_fields();
/// Names of the ground-truth object state entries (in order; one value each in
/// KitchenEnv::object_state()).
const std::vector<std::string>& object_state_fields();

/// Ranges of the seeded randomisation at reset.
struct RandomizationParams {
  double ee_range = 0.12;      ///< Half-width of the initial end-effector box (m).
  double object_range = 0.02;  ///< Half-width of object base position jitter (m).
  double kettle_range = 0.03;  ///< Half-width of the kettle start jitter (m).
  double joint_range = 0.03;   ///< Largest initial opening of doors and knobs (rad or m).
};

/// The kitchen with its gantry robot. Owns its mjModel and mjData; movable (a moved-from
/// environment may only be destroyed or assigned to), not copyable.
class KitchenEnv {
 public:
  /// Loads the built-in scene. Throws std::runtime_error with MuJoCo's message on failure.
  explicit KitchenEnv(RandomizationParams randomization = {});
  KitchenEnv(KitchenEnv&&) noexcept = default;
  KitchenEnv& operator=(KitchenEnv&&) noexcept = default;
  KitchenEnv(const KitchenEnv&) = delete;
  KitchenEnv& operator=(const KitchenEnv&) = delete;

  /// Resets to a randomised initial state drawn from `seed` (same seed, same state).
  void reset(std::uint64_t seed);
  /// Puts a part in its goal state as if its subtask had been done before the episode (door
  /// open, knob turned, kettle on the pad), then lets the scene settle for one control period.
  /// For scenes whose other parts vary beyond the reset's small jitter (single-skill clips).
  void put_in_goal_state(Subtask subtask);
  /// Applies one action for one control period (1/15 s of physics).
  void step(const Action& action);

  /// Mirrors another process's simulator for a scripted expert: resets with its `seed` (same
  /// scene randomisation) when that differs from the last one, then copies its `qpos` and grasp.
  /// Throws std::invalid_argument if `qpos` has the wrong size.
  void mirror(std::uint64_t seed, const std::vector<double>& qpos, std::optional<Subtask> grasped);
  /// The full MuJoCo qpos.
  std::vector<double> qpos() const;
  /// The seed of the last reset.
  std::uint64_t seed() const { return seed_; }

  /// Control steps since the last reset.
  int steps() const { return steps_; }
  /// One value per proprio_fields() entry: end-effector position and velocity, finger
  /// positions (m, m/s).
  Eigen::VectorXf proprio() const;
  /// One value per object_state_fields() entry: joint values of the six articulated parts,
  /// then kettle position and quaternion.
  Eigen::VectorXf object_state() const;
  /// Whether each subtask's goal state currently holds (index = subtask_index).
  std::array<bool, kNumSubtasks> completed() const;
  /// First control step at which each subtask held since the reset (evaluation only).
  const std::array<std::optional<int>, kNumSubtasks>& completion_steps() const {
    return completion_steps_;
  }

  /// End-effector (grasp point) position.
  Eigen::Vector3d ee_position() const;
  /// World position of the handle the gripper grasps for `subtask`.
  Eigen::Vector3d handle_position(Subtask subtask) const;
  /// Where the handle would be with the part's joint at `value` (kettle: unsupported, throws).
  Eigen::Vector3d handle_position_at(Subtask subtask, double value) const;
  /// The part's joint value (hinge angle in rad, slide in m); kettle: distance to the pad.
  double part_value(Subtask subtask) const;
  /// The joint value at which the expert stops (a bit beyond the completion threshold).
  static double part_goal_value(Subtask subtask);
  /// Centre of the kettle's target pad on the counter.
  Eigen::Vector3d kettle_target() const;
  /// Height of the kettle handle above the kettle base.
  double kettle_handle_height() const;
  /// The subtask whose part is currently held, if any.
  std::optional<Subtask> grasped() const { return grasped_; }
  /// Gripper fingers closed (position above 80% of travel).
  bool gripper_closed() const;

  /// Largest end-effector displacement per control step (m).
  static constexpr double kMaxDisplacement = 0.045;
  /// Distance from the grasp point to a handle within which closing the gripper grasps it (m).
  static constexpr double kGraspRadius = 0.035;

  /// The model (render state such as lamp emission is kept up to date in it).
  const mjModel* model() const { return model_.get(); }
  /// The data.
  const mjData* data() const { return data_.get(); }

 private:
  struct ModelDeleter {
    void operator()(mjModel* model) const { mj_deleteModel(model); }
  };
  struct DataDeleter {
    void operator()(mjData* data) const { mj_deleteData(data); }
  };

  /// The scene, compiled from kitchen_xml(); throws std::runtime_error with MuJoCo's error.
  static mjModel* compile_kitchen_model();
  int id(mjtObj type, const std::string& name) const;
  void update_visual_state();
  void update_completion();
  void try_grasp();
  void release();

  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  RandomizationParams randomization_;
  int substeps_ = 40;
  int steps_ = 0;
  std::uint64_t seed_ = 0;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_offset_ = Eigen::Vector3d::Zero();  // ee position - slide joint values
  double gripper_command_ = -1.0;
  std::optional<Subtask> grasped_;
  std::array<std::optional<int>, kNumSubtasks> completion_steps_;
  std::vector<mjtNum> body_pos0_;

  // cached ids
  std::array<int, 3> robot_qpos_{}, robot_dof_{}, robot_act_{};
  std::array<int, 2> finger_qpos_{}, finger_act_{};
  std::array<int, kNumSubtasks> part_joint_{}, handle_site_{}, grasp_eq_{};
  int ee_site_ = -1, kettle_target_site_ = -1, kettle_body_ = -1, column_body_ = -1;
  int lamp_mat_ = -1, burner_bottom_mat_ = -1, burner_top_mat_ = -1;
};

}  // namespace uvd::sim
