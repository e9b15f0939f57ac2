#pragma once
/// @file The kitchen as N in-process environments for reinforcement learning, stepped together:
/// the physics on worker threads while the calling thread renders (EGL) each environment whose
/// physics is done and sends its frame through the wire codec, the frozen encoder on the N frames
/// in one call, the reward and goal of each observation (clients/policy/rl_rewards.h: in process
/// or from uvdd), and ground-truth completion for the report only (never in the reward or the
/// inputs).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "clients/policy/rl_rewards.h"
#include "daemon/core/embeddings.h"
#include "daemon/core/reward.h"
#include "daemon/encode/encoder.h"
#include "sim/subtask.h"

namespace uvd::policy {

/// Row-major float matrix, one row per environment.
using EnvMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// What the environments are.
struct RlEnvSpec {
  int count = 8;                    ///< Environments.
  int width = 64;                   ///< Camera image width.
  int height = 64;                  ///< Camera image height.
  int max_steps = 100;              ///< Control steps per episode (then a new one starts).
  int physics_threads = 1;          ///< Threads stepping the physics (0: the caller, in turn).
  std::vector<sim::Subtask> order;  ///< Subtasks whose completion is reported.
  RewardParams reward;              ///< Eq. 8 constants; final_goal_only: the GCRL baseline.
  std::uint64_t seed_stream = 0;    ///< Episode k of the run starts from seed hash(stream, k).
  std::uint64_t first_episode = 0;  ///< k of the first episode (a resumed run goes on counting).
};

/// How one episode ended (ground truth, for the report).
struct EpisodeEnd {
  double episode_return = 0;  ///< Sum of the unscaled rewards.
  bool success = false;       ///< Every subtask of the order completed at some step.
  double completion = 0;      ///< Fraction of the order's subtasks completed.
};

/// Seconds spent, summed over every step of every environment.
struct EnvTimes {
  double physics = 0;       ///< KitchenEnv::reset and step (on the physics threads).
  double physics_wait = 0;  ///< The calling thread waiting for the physics.
  double render = 0;        ///< The EGL render.
  double encode = 0;        ///< The wire codec (JPEG) and the encoder.
  double reward = 0;        ///< The rewards (in process, or the round trip to uvdd).
};

/// N kitchens with one renderer. The policy input of an environment is
/// [phi(o), phi(g_i), proprioception], g_i its current subgoal as `rewards` gives it (the last
/// alone for the final-goal baseline). An action row [dx, dy, dz, gripper] is clipped to
/// [-1, 1] and the displacement scaled by KitchenEnv::kMaxDisplacement.
class KitchenEnvs {
 public:
  /// Resets every environment. `rewards` (null: in process, make_in_process_rewards) must
  /// outlive this. Throws std::invalid_argument for a bad spec or no subgoals.
  KitchenEnvs(const RlEnvSpec& spec, encode::Encoder& encoder, const Embeddings& subgoals,
              EnvRewards* rewards = nullptr);
  ~KitchenEnvs();
  KitchenEnvs(const KitchenEnvs&) = delete;
  KitchenEnvs& operator=(const KitchenEnvs&) = delete;

  /// Environments.
  int count() const;
  /// Entries of one input row: 2 D + proprioception.
  int input_dim() const;
  /// The current inputs, count() x input_dim().
  const EnvMatrix& inputs() const;
  /// Steps every environment with its row of `actions` (count() x 4); writes each one's reward
  /// and whether its episode ended (then it is reset, and inputs() shows the new one). Returns
  /// the episodes that ended.
  std::vector<EpisodeEnd> step(const EnvMatrix& actions, std::vector<float>& rewards,
                               std::vector<float>& dones);
  /// Episodes started so far (the next one is first_episode + this).
  std::uint64_t episodes_started() const;
  /// Where the time went.
  const EnvTimes& times() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The seed of episode `k` of stream `stream` (splitmix64 of both).
std::uint64_t episode_seed(std::uint64_t stream, std::uint64_t k);

}  // namespace uvd::policy
