#pragma once
/// @file The policy's torch module; included only by the translation units that use libtorch.

#include <torch/torch.h>

#include "clients/policy/policy.h"

namespace uvd::policy {

/// The MLP of Policy (see there), returning the Tanh output in [-1, 1] per action entry.
struct PolicyNetImpl : torch::nn::Module {
  explicit PolicyNetImpl(const PolicyDims& dims);
  /// observation, goal: N x D; proprio: N x P (raw); returns N x A normalised actions.
  torch::Tensor forward(const torch::Tensor& observation, const torch::Tensor& goal,
                        const torch::Tensor& proprio);

  torch::nn::BatchNorm1d visual_norm{nullptr};
  torch::nn::Linear proprio_in{nullptr};
  torch::nn::LayerNorm proprio_norm{nullptr};
  torch::nn::Sequential trunk{nullptr};
  torch::Tensor proprio_mean;  ///< Buffer: standardisation of the proprioception (from data).
  torch::Tensor proprio_std;   ///< Buffer.
  torch::Tensor proprio_keep;  ///< Buffer: 1 per proprioception entry seen, 0 per one ignored.
  torch::Tensor action_scale;  ///< Buffer: action = Tanh output * scale (per entry).
  torch::Tensor input_mean;    ///< Buffer (input_dim > 0): mean embedding, D.
  torch::Tensor input_basis;   ///< Buffer (input_dim > 0): D x input_dim PCA basis.
  bool projects = false;       ///< Whether input_dim > 0.
};
TORCH_MODULE(PolicyNet);

struct Policy::Impl {
  explicit Impl(const PolicyDims& d) : dims(d), net(d) {}
  PolicyDims dims;
  PolicyNet net;
};

}  // namespace uvd::policy
