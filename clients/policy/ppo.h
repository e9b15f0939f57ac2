#pragma once
/// @file Proximal policy optimisation (Schulman et al. 2017) on libtorch's C++ frontend behind a
/// torch-free interface: a Gaussian actor and a critic, two tanh MLPs, on running-normalised
/// inputs; the clipped objective with generalised advantage estimation, a value loss and an
/// entropy bonus, optimised over minibatch epochs with Adam; rewards scaled by the running
/// standard deviation of the discounted return.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "clients/policy/ppo_params.h"
#include "clients/policy/rl_envs.h"

namespace uvd::policy {

/// One rollout of `steps` x `envs` transitions, row t * envs + i for step t of environment i.
struct Rollout {
  int steps = 0;                   ///< Steps per environment.
  int envs = 0;                    ///< Environments.
  std::vector<float> inputs;       ///< Normalised inputs (as the policy saw them), row-major.
  std::vector<float> actions;      ///< Sampled (unclipped) actions, row-major.
  std::vector<float> log_probs;    ///< log pi(a | o) at sampling.
  std::vector<float> values;       ///< V(o) at sampling.
  std::vector<float> rewards;      ///< Scaled rewards.
  std::vector<float> dones;        ///< 1 where the transition ended its episode.
  std::vector<float> last_values;  ///< V of the observation after the last step, per env.
};

/// What the actor sampled for a batch of inputs.
struct PolicySample {
  EnvMatrix inputs;  ///< The normalised inputs.
  EnvMatrix actions;
  std::vector<float> log_probs;
  std::vector<float> values;
};

/// Losses of one update (means over its minibatches).
struct PpoUpdateStats {
  double policy_loss = 0;
  double value_loss = 0;
  double entropy = 0;
  double approx_kl = 0;      ///< Mean of (ratio - 1) - log ratio.
  double clip_fraction = 0;  ///< Share of samples whose ratio was clipped.
};

/// Actor, critic, normalisers and optimiser. Movable, not copyable.
class PpoAgent {
 public:
  /// Fresh weights drawn from `seed`. Throws std::invalid_argument for bad sizes or params.
  PpoAgent(int input_dim, int action_dim, const PpoParams& params, std::uint64_t seed);
  ~PpoAgent();
  PpoAgent(PpoAgent&&) noexcept;
  PpoAgent& operator=(PpoAgent&&) noexcept;

  /// Updates the input normaliser with `inputs`, then samples one action per row.
  PolicySample sample(const EnvMatrix& inputs);
  /// The mean action per row (no sampling; the normaliser is not updated): greedy evaluation.
  EnvMatrix greedy(const EnvMatrix& inputs);
  /// V per row (the normaliser is not updated).
  std::vector<float> values(const EnvMatrix& inputs);
  /// Divides each environment's reward by the running standard deviation of its discounted
  /// return (updated here; an ended episode starts its return over).
  std::vector<float> scale_rewards(const std::vector<float>& rewards,
                                   const std::vector<float>& dones);
  /// One PPO update (GAE, then epochs x minibatches) at Adam rate `learning_rate`.
  PpoUpdateStats update(const Rollout& rollout, double learning_rate);

  /// Trainable parameters.
  std::int64_t parameter_count() const;
  /// Writes weights, normalisers and optimiser state to `file`. Throws std::runtime_error
  /// naming the file.
  void save(const std::string& file) const;
  /// Reads what save() wrote into an agent of the same sizes. Throws std::runtime_error naming
  /// the file if it is missing or does not match.
  void load(const std::string& file);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uvd::policy
