#pragma once
/// @file Goal-conditioned behaviour cloning of a Policy on embedded, goal-labeled demonstrations
/// (AdamW, cosine decay, gradient-norm clipping; paper Appendix A, Table "IL training").

#include <cstdint>
#include <functional>
#include <vector>

#include "clients/policy/policy.h"
#include "clients/policy/training_set.h"

namespace uvd::policy {

/// How a policy is trained: optimisation (defaults: the paper's, except the number of steps)
/// and the two data/input levers that are off by default.
struct TrainOptions {
  int steps = 3000;             ///< Optimiser steps; the cosine decay reaches 0 at the end.
  int batch_size = 512;         ///< Samples per step (drawn uniformly with replacement).
  double learning_rate = 3e-4;  ///< Initial AdamW learning rate.
  double weight_decay = 0.01;   ///< AdamW weight decay.
  double max_grad_norm = 1.0;   ///< Gradient norm clipping.
  std::uint64_t seed = 0;       ///< Batch sampling.
  double drop_idle = 0;         ///< drop_idle_samples() threshold (m); 0 keeps every step.
  int input_dim = 0;            ///< The policy's PolicyDims::input_dim (0: no projection).
  /// Proprioception entries (indices) the policy does not see: their standardised input is held
  /// at 0, in training and in act() alike (the mask is stored with the weights).
  std::vector<int> proprio_ignore;
  /// weight_grasp_frames() weight: the frames where the demonstrator closes its gripper are
  /// drawn this many times as often (1: as every other frame).
  int grasp_weight = 1;
  /// lead_grasp_labels() lead: each grasp is labelled this many frames earlier (0: as recorded).
  int grasp_lead = 0;
};

/// Throws std::invalid_argument naming the offending field.
void validate(const TrainOptions& options);

/// Called after each step with (step, loss); 1-based step.
using StepCallback = std::function<void(int step, double loss)>;

/// What training produced.
struct TrainResult {
  std::vector<double> losses;  ///< Mean squared error of the normalised actions, per step.
  double seconds = 0;          ///< Wall time of the optimisation.
};

/// Sets the policy's normalisation (proprioception mean/std, action scale = largest |action|
/// per entry, the mask of options.proprio_ignore) from `data`, then minimises the mean squared
/// error of the normalised actions.
/// Throws std::invalid_argument if `data` does not match the policy's dims.
TrainResult train_policy(Policy& policy, const TrainingSet& data, const TrainOptions& options,
                         const StepCallback& on_step = {});

}  // namespace uvd::policy
