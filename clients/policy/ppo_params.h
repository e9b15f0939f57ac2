#pragma once
/// @file The hyperparameters of PPO (clients/policy/ppo.h), torch-free and simulator-free, so
/// the option table can take its defaults from them.

namespace uvd::policy {

/// PPO's hyperparameters (defaults: the usual ones for continuous control, as in CleanRL's
/// ppo_continuous_action).
struct PpoParams {
  double learning_rate = 3e-4;  ///< Adam's rate at the start (the caller may anneal it).
  double discount = 0.99;       ///< gamma of the return.
  double gae_lambda = 0.95;     ///< lambda of GAE.
  double clip = 0.2;            ///< Ratio clipping of the surrogate objective.
  int epochs = 10;              ///< Passes over each rollout.
  int minibatches = 4;          ///< Minibatches per pass.
  double value_coef = 0.5;      ///< Weight of the value loss.
  double entropy_coef = 0.0;    ///< Weight of the entropy bonus.
  double max_grad_norm = 0.5;   ///< Gradient norm clipping.
  int hidden = 64;              ///< Width of both hidden layers of actor and critic.
  double init_log_std = 0.0;    ///< Initial log standard deviation of the Gaussian.
  int rollout_steps = 128;      ///< Steps per environment between two updates.
};

/// Throws std::invalid_argument naming the offending field.
void validate(const PpoParams& params);

}  // namespace uvd::policy
