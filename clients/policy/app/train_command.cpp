/// @file `uvd-policy train`: embed a dataset (a lab's own or `uvd-sim generate`'s) with the
/// frozen encoder (or take its stored embeddings of that encoder), label goals, train the MLP
/// policy, write MODEL_DIR (weights, card.json, loss_curve.png).

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <thread>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/dataset_folder.h"
#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/proprio_entries.h"
#include "clients/policy/trainer.h"
#include "clients/term/progress_bar.h"
#include "daemon/encode/encoder.h"

namespace uvd::policy {
namespace {

void run(const PolicyConfig& config) {
  require(config.data, "data");
  require(config.out, "out");
  const LabelMethod labels = parse_label_method(config.labels, "--labels");
  TrainOptions train = train_options(config);
  train.proprio_ignore = proprio_entries(config.proprio_ignore);
  const DecomposeParams decompose = decompose_params(config);
  validate(train);
  validate(decompose);
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  const bool bars = !config.quiet && term::stderr_is_terminal();

  term::ProgressBar loading("embed", bars, "demos", "demos/s");
  std::vector<EmbeddedEpisode> demos = load_dataset(
      config.data, *encoder, [&](int done, int total) { loading.update(done, total); });
  loading.finish();
  if (!config.subgoal_encoder.empty() && labels.kind == LabelKind::kUvd) {
    auto subgoal_encoder = encode::make_encoder(config.subgoal_encoder);
    term::ProgressBar again("embed for subgoals", bars, "demos", "demos/s");
    attach_subgoal_embeddings(demos, config.data, *subgoal_encoder,
                              [&](int done, int total) { again.update(done, total); });
    again.finish();
    std::printf("train: UVD decomposes the embeddings of encoder %s; the policy sees %s's\n",
                subgoal_encoder->name().c_str(), encoder->name().c_str());
  }
  const std::size_t loaded = demos.size();
  const auto no_truth = std::count_if(demos.begin(), demos.end(),
                                      [](const EmbeddedEpisode& d) { return !d.has_ground_truth; });
  if (no_truth > 0 && labels.kind == LabelKind::kOracle) {
    const auto first = std::find_if(demos.begin(), demos.end(),
                                    [](const EmbeddedEpisode& d) { return !d.has_ground_truth; });
    throw std::invalid_argument(
        fmt::format("--labels oracle: needs the ground-truth completion steps of every demo "
                    "(meta.json completion_steps: only the sim has them), and {} of the {} "
                    "have none, the first {}; use final, uvd, uniform:W or random",
                    no_truth, loaded, first->folder));
  }
  // A failed demonstration teaches failure (as in `uvd-policy table`): dropped, and said so.
  // Without ground truth (a lab's own data) success is unknown: every demo is kept.
  demos.erase(
      std::remove_if(demos.begin(), demos.end(),
                     [](const EmbeddedEpisode& d) { return d.has_ground_truth && !d.complete(); }),
      demos.end());
  if (demos.empty()) {
    throw std::invalid_argument("--data: none of the " + std::to_string(loaded) +
                                " demonstrations completed its task order");
  }
  if (demos.size() < loaded) {
    std::printf("train: dropped %zu of %zu demos that did not complete their task order\n",
                loaded - demos.size(), loaded);
  }
  const auto precomputed = std::count_if(demos.begin(), demos.end(), [](const EmbeddedEpisode& d) {
    return d.embedded_from == dataset_files::kEmbeddings;
  });
  if (precomputed > 0) {
    std::printf(
        "train: %lld of %zu demos use their stored embeddings.npy (encoder %s, fingerprint %s)\n",
        static_cast<long long>(precomputed), demos.size(), encoder->name().c_str(),
        encoder->fingerprint().c_str());
  }
  if (no_truth > 0) {
    std::printf("train: %lld of %zu demos have no completion steps (not the sim's): all kept\n",
                static_cast<long long>(no_truth), loaded);
  }
  TrainingSet data = make_training_set(demos, labels, decompose, train.seed);
  const int lead_frames = lead_grasp_labels(data, demos, train.grasp_lead);
  if (train.grasp_lead > 0)
    std::printf("train: %d frames before the grasps relabelled \"close\" (lead %d)\n", lead_frames,
                train.grasp_lead);
  const int dropped_idle = drop_idle_samples(data, demos, train.drop_idle);
  if (dropped_idle > 0)
    std::printf(
        "train: left out %d of %d frames as idle (displacement < %g m, gripper unchanged)\n",
        dropped_idle, data.size(), train.drop_idle);
  if (train.batch_size > data.sample_count())
    std::fprintf(stderr,
                 "uvd-policy train: warning: --batch-size %d is more than the %d training frames: "
                 "every batch repeats frames (drawn with replacement)\n",
                 train.batch_size, data.sample_count());
  const int grasp_frames = weight_grasp_frames(data, demos, train.grasp_weight);
  if (train.grasp_weight > 1)
    std::printf("train: %d frames where the gripper closes, drawn %d times as often\n",
                grasp_frames, train.grasp_weight);
  std::set<std::string> orders;
  for (const EmbeddedEpisode& d : demos) orders.insert(d.order_text());

  PolicyDims dims;
  dims.embedding_dim = encoder->dim();
  dims.proprio_dim = static_cast<int>(data.proprio.cols());
  dims.action_dim = static_cast<int>(data.actions.cols());
  dims.input_dim = train.input_dim;
  Policy policy(dims, train.seed);
  const unsigned cpus = std::thread::hardware_concurrency();
  const std::string default_threads =
      fmt::format(" (--threads 0: libtorch's default; {} CPU{} here)", cpus, cpus == 1 ? "" : "s");
  std::printf(
      "train: %zu demos (%zu orders), %d frames, encoder %s, labels %s, %lld parameters, "
      "%d steps x batch %d, %d torch thread%s%s\n",
      demos.size(), orders.size(), data.size(), encoder->name().c_str(), labels.name().c_str(),
      static_cast<long long>(policy.parameter_count()), train.steps, train.batch_size, threads,
      threads == 1 ? "" : "s", config.threads == 0 ? default_threads.c_str() : "");
  std::fflush(stdout);

  term::ProgressBar progress("train", bars, "steps", "steps/s");
  std::vector<double> losses;  // the bar shows the figure the final line gives: final_loss()
  const TrainResult result = train_policy(policy, data, train, [&](int step, double loss) {
    losses.push_back(loss);
    progress.set_detail(fmt::format("loss {:.5f} (mean of the last 5%)", final_loss(losses)));
    progress.update(step, train.steps);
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
  card.steps = train.steps;
  card.batch_size = train.batch_size;
  card.learning_rate = train.learning_rate;
  card.weight_decay = train.weight_decay;
  card.max_grad_norm = train.max_grad_norm;
  card.seed = train.seed;
  card.drop_idle = train.drop_idle;
  card.dropped_idle = dropped_idle;
  card.proprio_ignored = train.proprio_ignore;
  card.grasp_weight = train.grasp_weight;
  card.grasp_lead = train.grasp_lead;
  if (labels.kind == LabelKind::kUvd) card.subgoal_encoder = config.subgoal_encoder;
  card.final_loss = final_loss(result.losses);
  card.train_seconds = result.seconds;
  card.threads = threads;
  save_policy_model(config.out, policy, card, result.losses);
  std::printf(
      "train: final loss %.5f (mean of the last 5%% of steps) after %d steps in %.1f s (%.1f "
      "ms/step); wrote %s\n",
      card.final_loss, card.steps, card.train_seconds, 1000.0 * card.train_seconds / card.steps,
      config.out.c_str());
}

}  // namespace

void add_train_command(CLI::App& app) {
  add_policy_command(
      app, "train",
      "Train the goal-conditioned MLP policy on a dataset (your own or `uvd-sim generate`'s)", run);
}

}  // namespace uvd::policy
