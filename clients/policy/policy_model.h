#pragma once
/// @file A trained policy on disk: MODEL_DIR/policy.pt (weights), card.json (what it was trained
/// with) and loss_curve.png. Loading checks the encoder it was trained with.

#include <cstdint>
#include <string>
#include <vector>

#include "clients/policy/policy.h"
#include "daemon/encode/encoder.h"

namespace uvd::policy {

/// card.json: what a model is and how it was trained.
struct ModelCard {
  std::string encoder;                       ///< Encoder spec, e.g. "pixel".
  std::string encoder_fingerprint;           ///< The encoder's fingerprint (16 hex digits).
  std::string subgoal_encoder;               ///< Encoder UVD's labels came from (empty: encoder).
  PolicyDims dims;                           ///< Input and output sizes.
  std::int64_t parameters = 0;               ///< Trainable parameters.
  std::string labels;                        ///< Label method name, e.g. "uvd".
  std::string data;                          ///< Dataset folder it was trained on.
  std::vector<std::string> training_orders;  ///< Distinct task orders of the demonstrations.
  int demos = 0;                             ///< Demonstrations.
  int samples = 0;                           ///< Frames.
  int steps = 0;                             ///< Optimiser steps.
  int batch_size = 0;                        ///< Samples per step.
  double learning_rate = 0;                  ///< Initial learning rate.
  double weight_decay = 0;                   ///< AdamW weight decay.
  double max_grad_norm = 0;                  ///< Gradient clipping.
  std::uint64_t seed = 0;                    ///< Training seed.
  double drop_idle = 0;                      ///< Idle-step threshold (m; 0: none dropped).
  int dropped_idle = 0;                      ///< Frames left out as idle.
  std::vector<int> proprio_ignored;          ///< Proprioception entries the policy does not see.
  int grasp_weight = 1;                      ///< How much more often grasp frames are drawn.
  int grasp_lead = 0;                        ///< Frames each grasp was labelled earlier.
  double final_loss = 0;                     ///< Mean loss of the last 5% of the steps.
  double train_seconds = 0;                  ///< Wall time of the optimisation.
  int threads = 0;                           ///< Torch intra-op threads used.
};

/// A policy with its card.
struct PolicyModel {
  Policy policy;
  ModelCard card;
};

/// Writes policy.pt, card.json and loss_curve.png (from `losses`) into `dir` (created if
/// missing). Throws std::runtime_error naming the file that could not be written.
void save_policy_model(const std::string& dir, const Policy& policy, const ModelCard& card,
                       const std::vector<double>& losses);

/// Reads a model written by save_policy_model. Throws std::invalid_argument if it was trained
/// with another encoder than `encoder` (by fingerprint) or if a file is missing or malformed.
PolicyModel load_policy_model(const std::string& dir, const encode::Encoder& encoder);

/// Mean of the last 5% of `losses` (at least one), the card's final loss.
double final_loss(const std::vector<double>& losses);

}  // namespace uvd::policy
