#include <dlfcn.h>

#include <stdexcept>
#include <string>

#include "clients/policy/policy_net.h"

namespace uvd::policy {
namespace {

constexpr int kProprioHidden = 512;
constexpr int kHidden[] = {1024, 512, 256};

void check_dims(const PolicyDims& d) {
  if (d.embedding_dim <= 0) throw std::invalid_argument("policy.embedding_dim: must be > 0");
  if (d.proprio_dim <= 0) throw std::invalid_argument("policy.proprio_dim: must be > 0");
  if (d.action_dim <= 0) throw std::invalid_argument("policy.action_dim: must be > 0");
  if (d.input_dim < 0 || d.input_dim > d.embedding_dim)
    throw std::invalid_argument("policy.input_dim: must be in [0, embedding_dim = " +
                                std::to_string(d.embedding_dim) + "]");
}

torch::Tensor row(const Eigen::Ref<const Eigen::VectorXf>& v, int expected, const char* name) {
  if (v.size() != expected) {
    throw std::invalid_argument(std::string("policy input ") + name + ": size " +
                                std::to_string(v.size()) + ", expected " +
                                std::to_string(expected));
  }
  // The caller's buffer outlives the forward pass; from_blob does not copy.
  return torch::from_blob(const_cast<float*>(v.data()), {1, expected}, torch::kFloat32);
}

// Debian's libtorch does its matrix products in OpenBLAS, whose thread pool
// torch::set_num_threads leaves alone: a 8 x 64 product was split over every core, and on a
// loaded machine the main thread waited for a starved BLAS worker (docs/rl.md#speed). Looked up
// at run time, as a libtorch built on another BLAS has no such function.
void set_openblas_threads(int threads) {
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(threads);
}

}  // namespace

int set_torch_threads(int threads) {
  if (threads < 0) throw std::invalid_argument("threads: must be >= 0");
  if (threads > 0) {
    torch::set_num_threads(threads);
    set_openblas_threads(threads);
  }
  return torch::get_num_threads();
}

PolicyNetImpl::PolicyNetImpl(const PolicyDims& dims) {
  check_dims(dims);
  projects = dims.input_dim > 0;
  const int width = projects ? dims.input_dim : dims.embedding_dim;
  visual_norm = register_module("visual_norm", torch::nn::BatchNorm1d(2 * width));
  proprio_in = register_module("proprio_in", torch::nn::Linear(dims.proprio_dim, kProprioHidden));
  proprio_norm = register_module(
      "proprio_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({kProprioHidden})));
  torch::nn::Sequential mlp;
  int in = 2 * width + kProprioHidden;
  for (int width : kHidden) {
    mlp->push_back(torch::nn::Linear(in, width));
    mlp->push_back(torch::nn::ReLU());
    in = width;
  }
  mlp->push_back(torch::nn::Linear(in, dims.action_dim));
  mlp->push_back(torch::nn::Tanh());
  trunk = register_module("trunk", mlp);
  proprio_mean = register_buffer("proprio_mean", torch::zeros({dims.proprio_dim}));
  proprio_std = register_buffer("proprio_std", torch::ones({dims.proprio_dim}));
  proprio_keep = register_buffer("proprio_keep", torch::ones({dims.proprio_dim}));
  action_scale = register_buffer("action_scale", torch::ones({dims.action_dim}));
  if (projects) {
    input_mean = register_buffer("input_mean", torch::zeros({dims.embedding_dim}));
    input_basis = register_buffer("input_basis", torch::zeros({dims.embedding_dim, width}));
  }
}

torch::Tensor PolicyNetImpl::forward(const torch::Tensor& observation, const torch::Tensor& goal,
                                     const torch::Tensor& proprio) {
  const auto project = [&](const torch::Tensor& e) {
    return projects ? torch::matmul(e - input_mean, input_basis) : e;
  };
  const torch::Tensor visual = visual_norm(torch::cat({project(observation), project(goal)}, 1));
  const torch::Tensor body =
      torch::tanh(proprio_norm(proprio_in((proprio - proprio_mean) / proprio_std * proprio_keep)));
  return trunk->forward(torch::cat({visual, body}, 1));
}

Policy::Policy(PolicyDims dims, std::uint64_t seed) {
  check_dims(dims);
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(dims);
}

Policy::~Policy() = default;
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;

const PolicyDims& Policy::dims() const { return impl_->dims; }

std::int64_t Policy::parameter_count() const {
  std::int64_t count = 0;
  for (const torch::Tensor& p : impl_->net->parameters()) count += p.numel();
  return count;
}

Eigen::VectorXf Policy::act(const Eigen::Ref<const Embedding>& observation,
                            const Eigen::Ref<const Embedding>& goal,
                            const Eigen::Ref<const Eigen::VectorXf>& proprio) {
  const PolicyDims& d = impl_->dims;
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  const torch::Tensor out = impl_->net->forward(row(observation, d.embedding_dim, "observation"),
                                                row(goal, d.embedding_dim, "goal"),
                                                row(proprio, d.proprio_dim, "proprio")) *
                            impl_->net->action_scale;
  Eigen::VectorXf action(d.action_dim);
  const torch::Tensor flat = out.contiguous();
  std::copy(flat.data_ptr<float>(), flat.data_ptr<float>() + d.action_dim, action.data());
  return action;
}

void Policy::save(const std::string& file) const {
  try {
    torch::save(impl_->net, file);
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot write policy weights " + file + ": " +
                             e.what_without_backtrace());
  }
}

void Policy::load(const std::string& file) {
  try {
    torch::load(impl_->net, file);
  } catch (const c10::Error& e) {
    throw std::runtime_error("cannot read policy weights " + file + ": " +
                             e.what_without_backtrace());
  }
}

}  // namespace uvd::policy
