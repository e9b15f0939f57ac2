#pragma once
/// @file The learned goal-conditioned policy (paper Appendix A, MLP policy) behind a torch-free
/// interface: embeddings and proprioception in, one action out.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

#include "daemon/core/embeddings.h"

namespace uvd::policy {

/// Sets libtorch's intra-op threads, and those of the OpenBLAS under it, for the whole process
/// (0 keeps their defaults, one per core); returns the number in use.
int set_torch_threads(int threads);

/// Sizes of the policy's inputs and output.
struct PolicyDims {
  int embedding_dim = 0;  ///< D of the frozen encoder (observation and goal alike).
  int proprio_dim = 0;    ///< Proprioception entries.
  int action_dim = 0;     ///< Action entries.
  /// Width the embeddings are projected to before the network (a fixed PCA basis fitted on the
  /// training frames by train_policy); 0: no projection, the network sees all D entries.
  int input_dim = 0;
};

/// [P phi(o), P phi(g)] -> BatchNorm1d (P: the optional fixed projection, see input_dim);
/// proprioception (standardised; entries the trainer was told to ignore held at 0) -> Linear(512)
/// + LayerNorm + Tanh; both concatenated -> Linear 1024, 512, 256 with ReLU -> Linear -> Tanh,
/// scaled per action entry. Movable, not copyable.
class Policy {
 public:
  /// A freshly initialised (untrained) policy; the initial weights are drawn from `seed`.
  /// Throws std::invalid_argument for a non-positive dimension.
  Policy(PolicyDims dims, std::uint64_t seed);
  ~Policy();
  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;

  /// The action for one observation (inference: BatchNorm uses its running statistics).
  /// Throws std::invalid_argument naming the input whose size does not match dims().
  Eigen::VectorXf act(const Eigen::Ref<const Embedding>& observation,
                      const Eigen::Ref<const Embedding>& goal,
                      const Eigen::Ref<const Eigen::VectorXf>& proprio);

  /// Input and output sizes.
  const PolicyDims& dims() const;
  /// Number of trainable parameters.
  std::int64_t parameter_count() const;

  /// Writes the weights and normalisation statistics (torch::save). Throws std::runtime_error
  /// naming the file on failure.
  void save(const std::string& file) const;
  /// Reads weights written by save() into a policy of the same dims. Throws std::runtime_error
  /// naming the file if it is missing or does not match.
  void load(const std::string& file);

  /// The implementation (defined in the torch translation units only).
  struct Impl;
  /// For the trainer.
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace uvd::policy
