/// @file `uvd-policy train`: embed a `uvd-sim generate` dataset with the frozen encoder, label
/// goals, train the MLP policy, write MODEL_DIR (weights, card.json, loss_curve.png).

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "clients/term/progress_bar.h"
#include "clients/policy/app/commands.h"
#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/trainer.h"
#include "daemon/encode/encoder.h"

namespace uvd::policy {
namespace {

struct TrainConfig {
  std::string data;
  std::string out;
  std::string labels = "uvd";
  std::string encoder = "pixel";
  TrainOptions train;
  DecomposeParams decompose;
  int threads = 0;
  bool quiet = false;
};

void run(const TrainConfig& config) {
  const LabelMethod labels = parse_label_method(config.labels, "--labels");
  validate(config.train);
  validate(config.decompose);
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  const bool bars = !config.quiet && term::stderr_is_terminal();

  term::ProgressBar loading("embed", bars, "demos", "demos/s");
  const std::vector<Demo> demos = load_dataset(
      config.data, *encoder, [&](int done, int total) { loading.update(done, total); });
  loading.finish();
  const TrainingSet data = make_training_set(demos, labels, config.decompose, config.train.seed);
  std::set<std::string> orders;
  for (const Demo& d : demos) orders.insert(d.order_text());

  PolicyDims dims;
  dims.embedding_dim = encoder->dim();
  dims.proprio_dim = static_cast<int>(data.proprio.cols());
  dims.action_dim = static_cast<int>(data.actions.cols());
  Policy policy(dims, config.train.seed);
  std::printf(
      "train: %zu demos (%zu orders), %d frames, encoder %s, labels %s, %lld parameters, "
      "%d steps x batch %d, %d threads\n",
      demos.size(), orders.size(), data.size(), encoder->name().c_str(), labels.name().c_str(),
      static_cast<long long>(policy.parameter_count()), config.train.steps, config.train.batch_size,
      threads);
  std::fflush(stdout);

  term::ProgressBar progress("train", bars, "steps", "steps/s");
  const TrainResult result = train_policy(policy, data, config.train, [&](int step, double loss) {
    progress.set_detail(fmt::format("loss {:.5f}", loss));
    progress.update(step, config.train.steps);
  });
  progress.finish();

  ModelCard card;
  card.encoder = encoder->name();
  card.encoder_fingerprint = encoder->fingerprint();
  card.dims = dims;
  card.parameters = policy.parameter_count();
  card.labels = labels.name();
  card.data = config.data;
  card.training_orders.assign(orders.begin(), orders.end());
  card.demos = static_cast<int>(demos.size());
  card.samples = data.size();
  card.steps = config.train.steps;
  card.batch_size = config.train.batch_size;
  card.learning_rate = config.train.learning_rate;
  card.weight_decay = config.train.weight_decay;
  card.max_grad_norm = config.train.max_grad_norm;
  card.seed = config.train.seed;
  card.final_loss = final_loss(result.losses);
  card.train_seconds = result.seconds;
  card.threads = threads;
  save_policy_model(config.out, policy, card, result.losses);
  std::printf("train: final loss %.5f after %d steps in %.1f s (%.1f ms/step); wrote %s\n",
              card.final_loss, card.steps, card.train_seconds,
              1000.0 * card.train_seconds / card.steps, config.out.c_str());
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto config = std::make_shared<TrainConfig>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train the goal-conditioned MLP policy on a `uvd-sim generate` dataset");
  cmd->add_option("--data", config->data, "Dataset folder (with index.json)")->required();
  cmd->add_option("--out", config->out, "Model folder to write")->required();
  cmd->add_option("--labels", config->labels, "Goal labels: final|uvd|uniform:W|random|oracle")
      ->capture_default_str();
  cmd->add_option("--encoder", config->encoder, "Frozen encoder: pixel|onnx:PATH")
      ->capture_default_str();
  cmd->add_option("--steps", config->train.steps, "Optimiser steps")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--batch-size", config->train.batch_size, "Samples per step")
      ->capture_default_str()
      ->check(CLI::Range(2, 65536));
  cmd->add_option("--lr", config->train.learning_rate, "Initial AdamW learning rate (cosine decay)")
      ->capture_default_str();
  cmd->add_option("--weight-decay", config->train.weight_decay, "AdamW weight decay")
      ->capture_default_str();
  cmd->add_option("--max-grad-norm", config->train.max_grad_norm, "Gradient norm clipping")
      ->capture_default_str();
  cmd->add_option("--seed", config->train.seed, "Seed (weights, batches, random labels)")
      ->capture_default_str();
  cmd->add_option("--min-interval", config->decompose.min_interval,
                  "UVD labels: minimal frames between subgoals (uvdd's default)")
      ->capture_default_str();
  cmd->add_option("--gamma", config->decompose.gamma, "UVD labels: RBF bandwidth (1/frame^2)")
      ->capture_default_str();
  cmd->add_option("--threads", config->threads, "Torch threads (0 = one per core)")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--quiet", config->quiet, "No progress bars");
  cmd->callback([config] { run(*config); });
}

}  // namespace uvd::policy
