#include "clients/policy/trainer.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "clients/policy/policy_net.h"

namespace uvd::policy {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kMinScale = 1e-3f;  // floor of a standardising scale

// A view of a row-major Eigen matrix as an N x C tensor (no copy; the matrix outlives it).
template <typename Matrix>
torch::Tensor view(const Matrix& m) {
  return torch::from_blob(const_cast<float*>(m.data()), {m.rows(), m.cols()}, torch::kFloat32);
}

void check_matches(const TrainingSet& data, const PolicyDims& d) {
  if (data.size() == 0) throw std::invalid_argument("training set: empty");
  if (data.embeddings.cols() != d.embedding_dim || data.proprio.cols() != d.proprio_dim ||
      data.actions.cols() != d.action_dim) {
    throw std::invalid_argument(
        "training set: embedding/proprio/action sizes " + std::to_string(data.embeddings.cols()) +
        "/" + std::to_string(data.proprio.cols()) + "/" + std::to_string(data.actions.cols()) +
        " do not match the policy's " + std::to_string(d.embedding_dim) + "/" +
        std::to_string(d.proprio_dim) + "/" + std::to_string(d.action_dim));
  }
  if (static_cast<int>(data.goal.size()) != data.size()) {
    throw std::invalid_argument("training set: one goal per sample expected");
  }
  for (const int row : data.samples)
    if (row < 0 || row >= data.size())
      throw std::invalid_argument("training set: sample row " + std::to_string(row) +
                                  " is out of range");
  if (data.sample_count() == 0) throw std::invalid_argument("training set: no samples left");
}

void check_ignored(const std::vector<int>& ignore, const PolicyDims& d) {
  for (const int entry : ignore)
    if (entry >= d.proprio_dim)
      throw std::invalid_argument("train.proprio_ignore: entry " + std::to_string(entry) +
                                  " is out of range (the proprioception has " +
                                  std::to_string(d.proprio_dim) + " entries)");
}

// The fixed input projection: the mean and the top `width` principal directions of the
// training frames (from the covariance of at most kPcaRows of them, evenly spaced).
void fit_projection(PolicyNetImpl& net, const torch::Tensor& embeddings, int width) {
  constexpr std::int64_t kPcaRows = 8192;
  const std::int64_t n = embeddings.size(0);
  const torch::Tensor rows =
      n <= kPcaRows
          ? embeddings
          : embeddings.index_select(0, torch::linspace(0, n - 1, kPcaRows).toType(torch::kInt64));
  const torch::Tensor mean = rows.mean({0});
  const torch::Tensor centred = (rows - mean).toType(torch::kFloat64);
  const torch::Tensor covariance =
      torch::matmul(centred.t(), centred) / std::max<std::int64_t>(1, rows.size(0) - 1);
  // eigh: ascending eigenvalues; the last `width` columns are the top directions.
  const torch::Tensor vectors = std::get<1>(torch::linalg::eigh(covariance, "L"));
  const torch::Tensor top = vectors.narrow(1, vectors.size(1) - width, width).flip({1});
  net.input_mean.copy_(mean);
  net.input_basis.copy_(top.toType(torch::kFloat32));
}

}  // namespace

void validate(const TrainOptions& o) {
  if (o.steps < 1) throw std::invalid_argument("train.steps: must be >= 1");
  if (o.batch_size < 2) throw std::invalid_argument("train.batch_size: must be >= 2 (BatchNorm)");
  if (!(o.learning_rate > 0)) throw std::invalid_argument("train.learning_rate: must be > 0");
  if (!(o.weight_decay >= 0)) throw std::invalid_argument("train.weight_decay: must be >= 0");
  if (!(o.max_grad_norm > 0)) throw std::invalid_argument("train.max_grad_norm: must be > 0");
  if (!(o.drop_idle >= 0)) throw std::invalid_argument("train.drop_idle: must be >= 0");
  if (o.input_dim < 0) throw std::invalid_argument("train.input_dim: must be >= 0");
  if (o.grasp_weight < 1) throw std::invalid_argument("train.grasp_weight: must be >= 1");
  if (o.grasp_lead < 0) throw std::invalid_argument("train.grasp_lead: must be >= 0");
  for (const int entry : o.proprio_ignore)
    if (entry < 0) throw std::invalid_argument("train.proprio_ignore: entries must be >= 0");
}

TrainResult train_policy(Policy& policy, const TrainingSet& data, const TrainOptions& options,
                         const StepCallback& on_step) {
  validate(options);
  check_matches(data, policy.dims());
  check_ignored(options.proprio_ignore, policy.dims());
  PolicyNet& net = policy.impl().net;
  torch::manual_seed(options.seed);

  const torch::Tensor embeddings = view(data.embeddings);
  const torch::Tensor actions = view(data.actions);
  const torch::Tensor proprio = view(data.proprio);
  const torch::Tensor goal_rows =
      torch::tensor(std::vector<std::int64_t>(data.goal.begin(), data.goal.end()), torch::kInt64);
  const torch::Tensor sample_rows =
      data.samples.empty()
          ? torch::Tensor()
          : torch::tensor(std::vector<std::int64_t>(data.samples.begin(), data.samples.end()),
                          torch::kInt64);
  {
    torch::NoGradGuard no_grad;
    if (net->projects) fit_projection(*net, embeddings, policy.dims().input_dim);
    const torch::Tensor mean = proprio.mean({0});
    net->proprio_mean.copy_(mean);
    net->proprio_std.copy_((proprio - mean).pow(2).mean({0}).sqrt().clamp_min(kMinScale));
    net->action_scale.copy_(actions.abs().amax({0}).clamp_min(kMinScale));
    net->proprio_keep.fill_(1.0f);
    for (const int entry : options.proprio_ignore) net->proprio_keep[entry] = 0.0f;
  }
  const torch::Tensor targets = actions / net->action_scale;

  torch::optim::AdamW optimizer(
      net->parameters(),
      torch::optim::AdamWOptions(options.learning_rate).weight_decay(options.weight_decay));
  net->train();
  TrainResult result;
  result.losses.reserve(options.steps);
  const auto start = std::chrono::steady_clock::now();
  for (int step = 0; step < options.steps; ++step) {
    // Cosine decay from the initial rate to 0 over the run.
    const double lr = 0.5 * options.learning_rate * (1.0 + std::cos(kPi * step / options.steps));
    for (auto& group : optimizer.param_groups()) {
      static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    }
    torch::Tensor rows = torch::randint(data.sample_count(), {options.batch_size}, torch::kInt64);
    if (sample_rows.defined()) rows = sample_rows.index_select(0, rows);
    const torch::Tensor predicted = net->forward(
        embeddings.index_select(0, rows),
        embeddings.index_select(0, goal_rows.index_select(0, rows)), proprio.index_select(0, rows));
    const torch::Tensor loss = torch::mse_loss(predicted, targets.index_select(0, rows));
    optimizer.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net->parameters(), options.max_grad_norm);
    optimizer.step();
    result.losses.push_back(loss.item<double>());
    if (on_step) on_step(step + 1, result.losses.back());
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  net->eval();
  return result;
}

}  // namespace uvd::policy
