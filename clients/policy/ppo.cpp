#include "clients/policy/ppo.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace uvd::policy {
namespace {

constexpr double kInputClip = 10.0;  // normalised inputs are clipped to +-this
constexpr double kVarEpsilon = 1e-8;
constexpr double kPi = 3.14159265358979323846;

torch::nn::Sequential tanh_mlp(int in, int hidden, int out, double last_gain) {
  torch::nn::Sequential net(torch::nn::Linear(in, hidden), torch::nn::Tanh(),
                            torch::nn::Linear(hidden, hidden), torch::nn::Tanh(),
                            torch::nn::Linear(hidden, out));
  // Orthogonal initialisation, gain sqrt(2) for the hidden layers (as CleanRL).
  const auto linears = net->modules(false);
  for (std::size_t i = 0; i < linears.size(); ++i) {
    if (auto* linear = linears[i]->as<torch::nn::LinearImpl>()) {
      const bool last = i + 1 == linears.size();
      torch::NoGradGuard no_grad;
      torch::nn::init::orthogonal_(linear->weight, last ? last_gain : std::sqrt(2.0));
      torch::nn::init::zeros_(linear->bias);
    }
  }
  return net;
}

// Running mean and variance of a batch stream (parallel Welford, float64), as buffers.
struct RunningStats {
  torch::Tensor mean, var, count;
  void update(const torch::Tensor& batch) {  // batch: N x K (or N)
    const torch::Tensor x = batch.to(torch::kFloat64);
    const double n = static_cast<double>(x.size(0));
    const torch::Tensor batch_mean = x.mean(0);
    const torch::Tensor batch_var = x.var(0, /*unbiased=*/false);
    const double c = count.item<double>();
    const double total = c + n;
    const torch::Tensor delta = batch_mean - mean;
    mean.add_(delta * (n / total));
    const torch::Tensor m2 = var * c + batch_var * n + delta.pow(2) * (c * n / total);
    var.copy_(m2 / total);
    count.fill_(total);
  }
};

torch::Tensor to_tensor(const EnvMatrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32)
      .clone();
}

EnvMatrix to_matrix(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  EnvMatrix m(c.size(0), c.size(1));
  std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), m.data());
  return m;
}

std::vector<float> to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

torch::Tensor blob(const std::vector<float>& v, std::vector<std::int64_t> shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32);
}

}  // namespace

void validate(const PpoParams& p) {
  if (!(p.learning_rate > 0)) throw std::invalid_argument("lr: must be > 0");
  if (!(p.discount > 0 && p.discount <= 1))
    throw std::invalid_argument("discount: must be in (0, 1]");
  if (!(p.gae_lambda >= 0 && p.gae_lambda <= 1))
    throw std::invalid_argument("gae-lambda: must be in [0, 1]");
  if (!(p.clip > 0)) throw std::invalid_argument("clip: must be > 0");
  if (p.epochs < 1) throw std::invalid_argument("epochs: must be >= 1");
  if (p.minibatches < 1) throw std::invalid_argument("minibatches: must be >= 1");
  if (!(p.value_coef >= 0)) throw std::invalid_argument("value-coef: must be >= 0");
  if (!(p.entropy_coef >= 0)) throw std::invalid_argument("entropy-coef: must be >= 0");
  if (!(p.max_grad_norm > 0)) throw std::invalid_argument("max-grad-norm: must be > 0");
  if (p.hidden < 1) throw std::invalid_argument("hidden: must be >= 1");
  if (p.rollout_steps < 1) throw std::invalid_argument("rollout-steps: must be >= 1");
  if (!std::isfinite(p.init_log_std)) throw std::invalid_argument("init-log-std: must be finite");
}

struct ActorCriticImpl : torch::nn::Module {
  ActorCriticImpl(int input_dim, int action_dim, const PpoParams& p) {
    actor = register_module("actor", tanh_mlp(input_dim, p.hidden, action_dim, 0.01));
    critic = register_module("critic", tanh_mlp(input_dim, p.hidden, 1, 1.0));
    log_std = register_parameter("log_std", torch::full({action_dim}, p.init_log_std));
    const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
    inputs.mean = register_buffer("input_mean", torch::zeros({input_dim}, f64));
    inputs.var = register_buffer("input_var", torch::ones({input_dim}, f64));
    inputs.count = register_buffer("input_count", torch::full({1}, 1e-4, f64));
    returns.mean = register_buffer("return_mean", torch::zeros({1}, f64));
    returns.var = register_buffer("return_var", torch::ones({1}, f64));
    returns.count = register_buffer("return_count", torch::full({1}, 1e-4, f64));
  }
  torch::Tensor normalise(const torch::Tensor& x) const {
    return ((x - inputs.mean.to(torch::kFloat32)) /
            (inputs.var + kVarEpsilon).sqrt().to(torch::kFloat32))
        .clamp(-kInputClip, kInputClip);
  }
  // log pi(a | x) summed over the action entries, and the entropy, per row.
  std::pair<torch::Tensor, torch::Tensor> log_prob_entropy(const torch::Tensor& x,
                                                           const torch::Tensor& action) {
    const torch::Tensor mean = actor->forward(x);
    const torch::Tensor stddev = log_std.exp();
    const torch::Tensor log_prob =
        (-(action - mean).pow(2) / (2 * stddev.pow(2)) - log_std - 0.5 * std::log(2 * kPi)).sum(-1);
    const torch::Tensor entropy =
        (0.5 + 0.5 * std::log(2 * kPi) + log_std).sum().expand({x.size(0)});
    return {log_prob, entropy};
  }

  torch::nn::Sequential actor{nullptr};
  torch::nn::Sequential critic{nullptr};
  torch::Tensor log_std;
  RunningStats inputs;
  RunningStats returns;
};
TORCH_MODULE(ActorCritic);

struct PpoAgent::Impl {
  Impl(int input_dim, int action_dim, const PpoParams& p)
      : params(p),
        net(input_dim, action_dim, p),
        optimizer(net->parameters(), torch::optim::AdamOptions(p.learning_rate).eps(1e-5)) {}
  PpoParams params;
  ActorCritic net;
  torch::optim::Adam optimizer;
  std::vector<double> discounted;  // per environment, for scale_rewards
};

PpoAgent::PpoAgent(int input_dim, int action_dim, const PpoParams& params, std::uint64_t seed) {
  validate(params);
  if (input_dim < 1 || action_dim < 1)
    throw std::invalid_argument("ppo: input and action sizes must be >= 1");
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(input_dim, action_dim, params);
}

PpoAgent::~PpoAgent() = default;
PpoAgent::PpoAgent(PpoAgent&&) noexcept = default;
PpoAgent& PpoAgent::operator=(PpoAgent&&) noexcept = default;

PolicySample PpoAgent::sample(const EnvMatrix& inputs) {
  torch::NoGradGuard no_grad;
  ActorCriticImpl& net = *impl_->net;
  const torch::Tensor raw = to_tensor(inputs);
  net.inputs.update(raw);
  const torch::Tensor x = net.normalise(raw);
  const torch::Tensor mean = net.actor->forward(x);
  const torch::Tensor action = mean + net.log_std.exp() * torch::randn_like(mean);
  PolicySample out;
  out.inputs = to_matrix(x);
  out.actions = to_matrix(action);
  out.log_probs = to_vector(net.log_prob_entropy(x, action).first);
  out.values = to_vector(net.critic->forward(x).squeeze(-1));
  return out;
}

EnvMatrix PpoAgent::greedy(const EnvMatrix& inputs) {
  torch::NoGradGuard no_grad;
  return to_matrix(impl_->net->actor->forward(impl_->net->normalise(to_tensor(inputs))));
}

std::vector<float> PpoAgent::values(const EnvMatrix& inputs) {
  torch::NoGradGuard no_grad;
  return to_vector(
      impl_->net->critic->forward(impl_->net->normalise(to_tensor(inputs))).squeeze(-1));
}

std::vector<float> PpoAgent::scale_rewards(const std::vector<float>& rewards,
                                           const std::vector<float>& dones) {
  torch::NoGradGuard no_grad;
  std::vector<double>& g = impl_->discounted;
  g.resize(rewards.size(), 0.0);
  std::vector<double> returns(rewards.size());
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    g[i] = g[i] * impl_->params.discount + rewards[i];
    returns[i] = g[i];
    if (dones[i] > 0) g[i] = 0.0;
  }
  ActorCriticImpl& net = *impl_->net;
  net.returns.update(torch::tensor(returns, torch::kFloat64).unsqueeze(1));
  const double scale = std::sqrt(net.returns.var.item<double>() + kVarEpsilon);
  std::vector<float> scaled(rewards.size());
  for (std::size_t i = 0; i < rewards.size(); ++i)
    scaled[i] = static_cast<float>(rewards[i] / scale);
  return scaled;
}

PpoUpdateStats PpoAgent::update(const Rollout& r, double learning_rate) {
  const PpoParams& p = impl_->params;
  ActorCriticImpl& net = *impl_->net;
  const int steps = r.steps, envs = r.envs, n = steps * envs;
  // Generalised advantage estimation (the episode's last transition does not bootstrap).
  std::vector<float> advantages(static_cast<std::size_t>(n)), returns(static_cast<std::size_t>(n));
  std::vector<double> next_advantage(static_cast<std::size_t>(envs), 0.0);
  for (int t = steps - 1; t >= 0; --t) {
    for (int i = 0; i < envs; ++i) {
      const std::size_t k = static_cast<std::size_t>(t * envs + i);
      const double next_value =
          t == steps - 1 ? r.last_values[static_cast<std::size_t>(i)] : r.values[k + envs];
      const double live = 1.0 - r.dones[k];
      const double delta = r.rewards[k] + p.discount * next_value * live - r.values[k];
      double& a = next_advantage[static_cast<std::size_t>(i)];
      a = delta + p.discount * p.gae_lambda * live * a;
      advantages[k] = static_cast<float>(a);
      returns[k] = static_cast<float>(a + r.values[k]);
    }
  }
  const std::int64_t input_dim = static_cast<std::int64_t>(r.inputs.size()) / n;
  const std::int64_t action_dim = static_cast<std::int64_t>(r.actions.size()) / n;
  const torch::Tensor inputs = blob(r.inputs, {n, input_dim});
  const torch::Tensor actions = blob(r.actions, {n, action_dim});
  const torch::Tensor old_log_probs = blob(r.log_probs, {n});
  const torch::Tensor adv = blob(advantages, {n});
  const torch::Tensor ret = blob(returns, {n});

  for (auto& group : impl_->optimizer.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);
  const std::int64_t batch = std::max<std::int64_t>(1, n / p.minibatches);
  PpoUpdateStats stats;
  int count = 0;
  for (int epoch = 0; epoch < p.epochs; ++epoch) {
    const torch::Tensor order = torch::randperm(n, torch::kInt64);
    for (std::int64_t start = 0; start + batch <= n; start += batch) {
      const torch::Tensor rows = order.narrow(0, start, batch);
      const torch::Tensor x = inputs.index_select(0, rows);
      auto [log_prob, entropy] = net.log_prob_entropy(x, actions.index_select(0, rows));
      const torch::Tensor log_ratio = log_prob - old_log_probs.index_select(0, rows);
      const torch::Tensor ratio = log_ratio.exp();
      torch::Tensor a = adv.index_select(0, rows);
      a = (a - a.mean()) / (a.std() + 1e-8);
      const torch::Tensor policy_loss =
          torch::max(-a * ratio, -a * ratio.clamp(1.0 - p.clip, 1.0 + p.clip)).mean();
      const torch::Tensor value = net.critic->forward(x).squeeze(-1);
      const torch::Tensor value_loss = 0.5 * (value - ret.index_select(0, rows)).pow(2).mean();
      const torch::Tensor entropy_mean = entropy.mean();
      const torch::Tensor loss =
          policy_loss - p.entropy_coef * entropy_mean + p.value_coef * value_loss;
      impl_->optimizer.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(net.parameters(), p.max_grad_norm);
      impl_->optimizer.step();
      torch::NoGradGuard no_grad;
      stats.policy_loss += policy_loss.item<double>();
      stats.value_loss += value_loss.item<double>();
      stats.entropy += entropy_mean.item<double>();
      stats.approx_kl += ((ratio - 1) - log_ratio).mean().item<double>();
      stats.clip_fraction += ((ratio - 1).abs() > p.clip).to(torch::kFloat32).mean().item<double>();
      ++count;
    }
  }
  if (count > 0) {
    stats.policy_loss /= count;
    stats.value_loss /= count;
    stats.entropy /= count;
    stats.approx_kl /= count;
    stats.clip_fraction /= count;
  }
  return stats;
}

std::int64_t PpoAgent::parameter_count() const {
  std::int64_t total = 0;
  for (const auto& parameter : impl_->net->parameters()) total += parameter.numel();
  return total;
}

void PpoAgent::save(const std::string& file) const {
  try {
    torch::serialize::OutputArchive archive;
    impl_->net->save(archive);
    torch::serialize::OutputArchive optimizer;
    impl_->optimizer.save(optimizer);
    archive.write("optimizer", optimizer);
    archive.save_to(file);
  } catch (const c10::Error& e) {
    throw std::runtime_error(file + ": cannot write the agent: " + e.what_without_backtrace());
  }
}

void PpoAgent::load(const std::string& file) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(file);
    impl_->net->load(archive);
    torch::serialize::InputArchive optimizer;
    archive.read("optimizer", optimizer);
    impl_->optimizer.load(optimizer);
  } catch (const c10::Error& e) {
    throw std::runtime_error(file + ": cannot read the agent (missing, or of other sizes): " +
                             e.what_without_backtrace());
  }
}

}  // namespace uvd::policy
