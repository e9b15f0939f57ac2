#pragma once
/// @file The scripted expert: completes an ordered list of subtasks with seeded noise.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim/kitchen_env.h"
#include "sim/subtask.h"

namespace uvd::sim {

/// How the expert's timing varies (drawn from its seed).
enum class ExpertTiming {
  kRegular,  ///< Nearly the same time on every subtask: one speed per episode, short pauses.
  kHuman,    ///< Like a human demonstrator: a speed per movement, pauses, occasional hesitation.
};

/// Parses "human" or "regular"; throws std::invalid_argument naming `option`.
ExpertTiming parse_expert_timing(const std::string& text, const std::string& option);
/// "human" or "regular".
const char* expert_timing_name(ExpertTiming timing);

/// Motion parameters of the expert (per-episode variation is drawn from its seed).
/// The defaults are the regular timing; human_timing() adds the human-like variation.
struct ExpertParams {
  double speed = 0.035;                ///< Nominal end-effector speed (m per control step).
  double speed_jitter = 0.2;           ///< Per-episode speed scale drawn from 1 +- this.
  double action_noise = 0.0015;        ///< Gaussian noise on every displacement (m, std).
  double waypoint_jitter = 0.01;       ///< Uniform jitter of approach and retreat points (m).
  double retreat = 0.0;                ///< Back-off from a released handle (m; 0 = none).
  int pause_min = 0;                   ///< Shortest pause after a subtask (control steps).
  int pause_max = 2;                   ///< Longest pause after a subtask (control steps).
  int max_retries = 3;                 ///< Grasp attempts per subtask before giving up on it.
  int max_steps_per_subtask = 200;     ///< Gives up on a subtask after this many steps.
  double movement_speed_jitter = 0.0;  ///< Each movement's speed scaled by 1 +- this.
  int pause_before_max = 0;            ///< Longest still pause before starting a subtask.
  double hesitation_rate = 0.0;        ///< Chance per moving step of stopping for a moment.
  int hesitation_min = 0;              ///< Shortest hesitation (control steps).
  int hesitation_max = 0;              ///< Longest hesitation (control steps).

  /// Today's regular timing (the defaults) or the human-like one.
  static ExpertParams with_timing(ExpertTiming timing);
};

/// What the expert is doing right now.
enum class ExpertPhase {
  kApproach,
  kReach,
  kGrasp,
  kManipulate,
  kRelease,
  kRetreat,
  kPause,
  kDone
};

/// Name of a phase, e.g. "approach".
const char* phase_name(ExpertPhase phase);

/// Drives the gantry through each subtask in order: approach the handle, grasp, move the part
/// to its goal along its joint's path (the kettle: lift, carry, place), release, back off, pause.
/// Reads privileged state from the environment; call act() once per control step.
class ScriptedExpert {
 public:
  /// Throws std::invalid_argument for an empty order or bad parameters.
  ScriptedExpert(std::vector<Subtask> order, std::uint64_t seed, ExpertParams params = {});

  /// The next action for the environment's current state.
  Action act(const KitchenEnv& env);

  /// All subtasks attempted (successfully or not).
  bool done() const { return phase_ == ExpertPhase::kDone; }
  /// Subtasks given up on (too many failed grasps or steps).
  const std::vector<Subtask>& failed() const { return failed_; }
  /// Index in the order of the subtask being worked on.
  int current() const { return current_; }
  /// The current phase.
  ExpertPhase phase() const { return phase_; }
  /// The task order.
  const std::vector<Subtask>& order() const { return order_; }

 private:
  Action move_towards(const KitchenEnv& env, const Eigen::Vector3d& aim, double gripper);
  Action manipulate(const KitchenEnv& env);
  /// The release phase: open, then retry a stalled part, end after the last subtask, or go on
  /// to the retreat or the pause.
  Action release(const KitchenEnv& env);
  /// After a failed attempt: the subtask again from the approach, or give up after too many.
  Action retry(const KitchenEnv& env);
  void start_subtask(const KitchenEnv& env);
  void enter(ExpertPhase phase);
  void give_up();
  void next_subtask();
  Eigen::Vector3d jitter();
  void draw_movement_speed();
  bool start_hesitation();
  Action decide(const KitchenEnv& env);

  std::vector<Subtask> order_;
  ExpertParams params_;
  std::mt19937_64 rng_;
  double episode_speed_ = 0.02;  // the episode's speed
  double speed_ = 0.02;          // the current movement's speed
  double movement_scale_ = 1.0;  // the current movement's factor (also on joint rates)
  int still_steps_ = 0;          // remaining steps of a pause-before or a hesitation
  double last_gripper_ = -1.0;
  int current_ = 0;
  ExpertPhase phase_ = ExpertPhase::kApproach;
  bool started_ = false;
  bool giving_up_ = false;
  int phase_steps_ = 0;
  int subtask_steps_ = 0;
  int retries_ = 0;
  int pause_length_ = 0;
  int kettle_waypoint_ = 0;
  double best_progress_ = 0.0;
  int stalled_steps_ = 0;
  Eigen::Vector3d approach_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d retreat_ = Eigen::Vector3d::Zero();
  std::vector<Subtask> failed_;
};

}  // namespace uvd::sim
