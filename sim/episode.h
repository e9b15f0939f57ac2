#pragma once
/// @file One scripted demonstration: run the expert, record every step.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "sim/expert.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::sim {

/// What to record.
struct EpisodeSpec {
  std::vector<Subtask> order;  ///< Subtasks in the order the expert does them.
  std::uint64_t seed = 0;      ///< Seeds the initial state and the expert's noise.
  int max_steps = 600;         ///< Hard cap on control steps.
  int final_hold = 1;          ///< Still frames appended after the expert is done.
  ExpertParams expert;         ///< Expert motion parameters.
  /// DART (Laskey et al. 2017): the environment executes the expert's displacement plus
  /// Gaussian noise of this standard deviation per axis (m), while the episode records the
  /// expert's own action; the expert then acts from the perturbed state, so the data shows how
  /// to recover from small drifts. 0: the expert's action is executed as is.
  double dart_noise = 0.0;
  /// Parts put in their goal state right after the reset (KitchenEnv::put_in_goal_state), so
  /// the scene shows them done before the expert starts on `order`.
  std::vector<Subtask> done_at_start;
  /// The first this many subtasks of `order` are done before the recording starts (off
  /// camera): the episode begins where the expert starts the next one, with the robot where
  /// the last left it. The episode's order and completions are those of the rest.
  int off_camera = 0;
};

/// A recorded episode: T observations, each with the action taken after it.
struct Episode {
  std::vector<Subtask> order;   ///< Task order.
  std::uint64_t seed = 0;       ///< Seed.
  std::vector<cv::Mat> frames;  ///< T RGB frames (CV_8UC3), frame t is the state after t steps.
  /// T x Action::kSize: [dx, dy, dz, gripper] per step.
  Eigen::Matrix<float, Eigen::Dynamic, Action::kSize, Eigen::RowMajor> actions;
  /// T x proprio_fields().size().
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> proprio;
  /// T x object_state_fields().size().
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> object_state;
  /// Per entry of `order`: first frame index showing the subtask complete (ground truth).
  std::vector<std::optional<int>> completion_steps;
  /// Subtasks the expert gave up on.
  std::vector<Subtask> failed;

  /// Number of frames T.
  int size() const { return static_cast<int>(frames.size()); }
  /// True if every subtask of the order completed.
  bool success() const;
  /// The ground-truth completion frames that exist, in order.
  std::vector<int> completion_frames() const;
};

/// The expert's noise seed for an episode seed (shared by every process running the expert).
inline std::uint64_t expert_seed(std::uint64_t episode_seed) {
  return episode_seed ^ 0x9E3779B97F4A7C15ull;
}

/// Called after each recorded step with the frame index and the frame.
using StepCallback = std::function<void(int index, const cv::Mat& frame)>;

/// Resets `env` with the spec's seed and runs the expert until it is done (or max_steps),
/// rendering one frame per control step. `on_step` (optional) sees each frame as it is made.
Episode run_expert_episode(KitchenEnv& env, Renderer& renderer, const EpisodeSpec& spec,
                           const StepCallback& on_step = {});

}  // namespace uvd::sim
