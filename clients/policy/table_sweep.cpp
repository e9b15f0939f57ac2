#include "clients/policy/table_sweep.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

#include "clients/policy/demo_dataset.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/rollout.h"
#include "clients/policy/training_set.h"
#include "daemon/bus/bus.h"
#include "sim/episode.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::policy {
namespace {

constexpr int kConditioningAttempts = 10;
constexpr int kConditioningSeedOffset = 900;  // + attempt (< 100): within the order's 1000 seeds

// Seeds: demonstrations, conditioning demonstrations and rollouts never share an initial state.
std::uint64_t training_demo_seed(const SweepSpec& s, int order, int n) {
  return s.seed + 1000ull * static_cast<std::uint64_t>(order) + static_cast<std::uint64_t>(n);
}
std::uint64_t conditioning_demo_seed(const SweepSpec& s, int order) {
  return s.seed + 1000ull * static_cast<std::uint64_t>(order) + kConditioningSeedOffset;
}
std::uint64_t rollout_seed(const SweepSpec& s, int order, int k) {
  return s.seed + 1000000ull + 1000ull * static_cast<std::uint64_t>(order) +
         static_cast<std::uint64_t>(k);
}

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd m;
  if (values.empty()) return m;
  m.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double var = 0;
  for (double v : values) var += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(var / values.size());
  return m;
}

// Every order's demonstrations: training[order] (trained on where the order is in-domain;
// the authors' protocol starts rollouts from them) and conditioning[order] (never trained on;
// new-initial-state rollouts follow it; recorded only when there are such rollouts).
struct DemoSet {
  std::vector<std::vector<EmbeddedEpisode>> training;
  std::vector<EmbeddedEpisode> conditioning;
};

DemoSet record_demos(const SweepSpec& spec, const std::vector<std::vector<sim::Subtask>>& orders,
                     encode::Encoder& encoder, encode::Encoder* subgoal_encoder,
                     SweepResult& result, const SweepProgress& progress) {
  sim::KitchenEnv env;
  sim::Renderer renderer(env.model(), spec.width, spec.height);
  const bool conditions = spec.new_start_rollouts > 0;
  const int per_order = spec.demos_per_order + (conditions ? 1 : 0);
  const int total = static_cast<int>(orders.size()) * per_order;
  DemoSet set;
  set.training.resize(orders.size());
  int done = 0;
  for (std::size_t o = 0; o < orders.size(); ++o) {
    for (int n = 0; n < per_order; ++n) {
      const bool conditioning = n == spec.demos_per_order;
      // A failed demonstration teaches failure: it is dropped (and counted). Every order needs
      // its conditioning demonstration, so that one is re-drawn from the next seeds.
      for (int attempt = 0; attempt < kConditioningAttempts; ++attempt) {
        sim::EpisodeSpec episode_spec;
        episode_spec.order = orders[o];
        episode_spec.seed = conditioning
                                ? conditioning_demo_seed(spec, static_cast<int>(o)) + attempt
                                : training_demo_seed(spec, static_cast<int>(o), n);
        episode_spec.max_steps = spec.demo_max_steps;
        episode_spec.expert = spec.expert;
        episode_spec.dart_noise = conditioning ? 0.0 : spec.dart_noise;
        const sim::Episode episode = sim::run_expert_episode(env, renderer, episode_spec);
        ++result.demos;
        result.demo_frames += episode.size();
        if (episode.success()) {
          EmbeddedEpisode demo = embed_episode(
              episode, sim::default_episode_id(orders[o], episode.seed), encoder, subgoal_encoder);
          (conditioning ? set.conditioning : set.training[o]).push_back(std::move(demo));
          break;
        }
        ++result.failed_demos;
        if (!conditioning) break;
        if (attempt + 1 == kConditioningAttempts) {
          throw std::runtime_error("sweep: the expert failed every conditioning demo of " +
                                   sim::format_task_order(orders[o]));
        }
      }
      if (progress) progress("demos", ++done, total);
    }
  }
  return set;
}

}  // namespace

int cell_count(const SweepSpec& spec) {
  return static_cast<int>(spec.methods.size()) * spec.partitions;
}

void validate(const SweepSpec& s) {
  const int orders = static_cast<int>(sim::all_orders(s.task_set).size());
  if (s.task_set.empty()) throw std::invalid_argument("sweep.tasks: empty task set");
  if (s.partitions < 1) throw std::invalid_argument("sweep.partitions: must be >= 1");
  if (s.held_out < 1 || s.held_out >= orders) {
    throw std::invalid_argument("sweep.held_out: must be in [1, " + std::to_string(orders - 1) +
                                "] for " + std::to_string(orders) + " orders");
  }
  // Seeds per order: 0..N-1 train, from 900 condition (see conditioning_demo_seed).
  if (s.demos_per_order < 1 || s.demos_per_order >= kConditioningSeedOffset) {
    throw std::invalid_argument("sweep.demos_per_order: must be in [1, " +
                                std::to_string(kConditioningSeedOffset - 1) + "]");
  }
  if (s.rollouts_per_order < 1 || s.rollouts_per_order > s.demos_per_order) {
    throw std::invalid_argument("sweep.rollouts_per_order: must be in [1, demos_per_order = " +
                                std::to_string(s.demos_per_order) +
                                "] (each starts from one demonstration's state)");
  }
  if (s.new_start_rollouts < 0) {
    throw std::invalid_argument("sweep.new_start_rollouts: must be >= 0");
  }
  if (!(s.dart_noise >= 0)) throw std::invalid_argument("sweep.dart_noise: must be >= 0");
  if (s.methods.empty()) throw std::invalid_argument("sweep.methods: none given");
  if (s.only_cell < -1 || s.only_cell >= cell_count(s)) {
    throw std::invalid_argument("sweep.only_cell: must be -1 (all) or in [0, " +
                                std::to_string(cell_count(s) - 1) + "] (methods x partitions)");
  }
  if (s.rollout_max_steps < 1) throw std::invalid_argument("sweep.rollout_max_steps: must be >= 1");
  validate(s.train);
  validate(s.decompose);
}

std::vector<int> training_order_indices(int num_orders, int held_out, std::uint64_t seed,
                                        int partition) {
  std::vector<int> indices(num_orders);
  std::iota(indices.begin(), indices.end(), 0);
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(partition) + 1);
  std::shuffle(indices.begin(), indices.end(), rng);
  indices.resize(num_orders - held_out);
  std::sort(indices.begin(), indices.end());
  return indices;
}

namespace {

// Rolls out one trained policy on every order under both protocols (evaluate_rollouts: own
// kitchen and renderer, as it runs on its own thread while the next policy trains) and fills
// the cell's counts.
void evaluate_cell(const SweepSpec& spec, const std::vector<std::vector<sim::Subtask>>& orders,
                   const DemoSet& demos, const std::set<int>& in_domain, const LabelMethod& method,
                   std::uint64_t label_seed, Policy& policy, encode::Encoder& encoder,
                   SweepCell& cell, std::vector<double>& policy_ms) {
  struct Tag {
    int order;
    bool new_start;
  };
  std::vector<ConditionedRollouts> items;
  std::vector<Tag> tags;
  const auto add = [&](int o, const EmbeddedEpisode& demo, std::vector<std::uint64_t> seeds,
                       bool new_start) {
    ConditionedRollouts item;
    item.demo = &demo;
    item.subgoals = demo_subgoals(demo, method, spec.decompose, label_seed);
    item.order = orders[o];
    item.seeds = std::move(seeds);
    items.push_back(std::move(item));
    tags.push_back({o, new_start});
  };
  for (int o = 0; o < static_cast<int>(orders.size()); ++o) {
    // The authors' protocol: one rollout per demonstration, from its own initial state (fewer
    // where the expert failed some of the order's demonstrations).
    const std::vector<EmbeddedEpisode>& own = demos.training[o];
    const int k_max = std::min<int>(spec.rollouts_per_order, static_cast<int>(own.size()));
    for (int k = 0; k < k_max; ++k) add(o, own[k], {own[k].seed}, false);
    if (spec.new_start_rollouts > 0) {
      std::vector<std::uint64_t> seeds;
      for (int k = 0; k < spec.new_start_rollouts; ++k) seeds.push_back(rollout_seed(spec, o, k));
      add(o, demos.conditioning[o], std::move(seeds), true);
    }
  }
  evaluate_rollouts(encoder, policy, items, spec.rollout_max_steps, spec.relay,
                    [&](std::size_t i, std::uint64_t seed, const RolloutResult& r) {
                      const bool id = in_domain.count(tags[i].order) > 0;
                      RolloutTally& tally = tags[i].new_start
                                                ? (id ? cell.in_domain_new : cell.out_of_domain_new)
                                                : (id ? cell.in_domain : cell.out_of_domain);
                      tally.add(r);
                      cell.rollouts.push_back({tags[i].order, seed, tags[i].new_start, r.completed,
                                               r.steps, items[i].subgoals});
                      policy_ms.insert(policy_ms.end(), r.policy_ms.begin(), r.policy_ms.end());
                    });
}

SweepRow summarize_method(const std::string& method, const std::vector<SweepCell>& cells) {
  SweepRow row;
  row.method = method;
  const auto over_cells = [&](auto metric) {
    std::vector<double> values;
    for (const SweepCell& c : cells) {
      if (c.method == method) values.push_back(metric(c));
    }
    return mean_std(values);
  };
  row.id_success = over_cells([](const SweepCell& c) { return c.in_domain.success(); });
  row.id_completion = over_cells([](const SweepCell& c) { return c.in_domain.completion(); });
  row.ood_success = over_cells([](const SweepCell& c) { return c.out_of_domain.success(); });
  row.ood_completion = over_cells([](const SweepCell& c) { return c.out_of_domain.completion(); });
  row.id_new_success = over_cells([](const SweepCell& c) { return c.in_domain_new.success(); });
  row.id_new_completion =
      over_cells([](const SweepCell& c) { return c.in_domain_new.completion(); });
  row.ood_new_success =
      over_cells([](const SweepCell& c) { return c.out_of_domain_new.success(); });
  row.ood_new_completion =
      over_cells([](const SweepCell& c) { return c.out_of_domain_new.completion(); });
  return row;
}

}  // namespace

std::vector<SweepRow> summarize_cells(const std::vector<LabelMethod>& methods,
                                      const std::vector<SweepCell>& cells) {
  std::vector<SweepRow> rows;
  for (const LabelMethod& method : methods) rows.push_back(summarize_method(method.name(), cells));
  return rows;
}

SweepResult run_sweep(const SweepSpec& spec, encode::Encoder& encoder,
                      const SweepProgress& progress, const CellDone& cell_done,
                      encode::Encoder* subgoal_encoder) {
  validate(spec);
  const std::int64_t start = bus::steady_ns();
  const std::vector<std::vector<sim::Subtask>> orders = sim::all_orders(spec.task_set);
  const int num_orders = static_cast<int>(orders.size());
  SweepResult result;
  const DemoSet demos = record_demos(spec, orders, encoder, subgoal_encoder, result, progress);
  result.demo_seconds = bus::seconds_since(start);

  const EmbeddedEpisode* any = nullptr;
  for (const std::vector<EmbeddedEpisode>& of_order : demos.training) {
    if (!of_order.empty()) any = &of_order.front();
  }
  if (!any) throw std::runtime_error("sweep: the expert failed every demonstration");
  PolicyDims dims;
  dims.embedding_dim = static_cast<int>(any->embeddings.cols());
  dims.proprio_dim = static_cast<int>(any->proprio.cols());
  dims.action_dim = static_cast<int>(any->actions.cols());
  dims.input_dim = spec.train.input_dim;

  // One cell per (method, partition). While cell i's rollouts run on a second thread, cell i+1
  // trains on this one (the two use different cores; every result is the same as in sequence).
  const int num_cells = cell_count(spec);
  std::vector<int> to_run;
  for (int c = 0; c < num_cells; ++c) {
    if (spec.only_cell < 0 || c == spec.only_cell) to_run.push_back(c);
  }
  result.cells.resize(num_cells);
  std::vector<std::set<int>> in_domain(spec.partitions);
  for (int p = 0; p < spec.partitions; ++p) {
    const std::vector<int> idx = training_order_indices(num_orders, spec.held_out, spec.seed, p);
    in_domain[p] = std::set<int>(idx.begin(), idx.end());
  }
  std::vector<std::vector<double>> policy_ms_of(num_cells);
  std::future<double> pending;  // the running rollouts; returns their seconds
  std::unique_ptr<Policy> evaluating;
  int pending_cell = -1;
  const auto finish_pending = [&] {
    if (!pending.valid()) return;
    result.rollout_seconds += pending.get();
    evaluating.reset();
    if (cell_done) cell_done(result.cells[pending_cell]);
  };
  const int total_steps = static_cast<int>(to_run.size()) * spec.train.steps;
  for (std::size_t run = 0; run < to_run.size(); ++run) {
    const int c = to_run[run];
    const LabelMethod& method = spec.methods[c / spec.partitions];
    const int p = c % spec.partitions;
    SweepCell& cell = result.cells[c];
    cell.method = method.name();
    cell.partition = p;
    std::vector<EmbeddedEpisode> training;
    for (int o = 0; o < num_orders; ++o) {
      const std::string name = sim::format_task_order(orders[o]);
      if (in_domain[p].count(o)) {
        cell.training_orders.push_back(name);
        training.insert(training.end(), demos.training[o].begin(), demos.training[o].end());
      } else {
        cell.held_out_orders.push_back(name);
      }
    }
    TrainOptions train = spec.train;
    train.seed = spec.train.seed + static_cast<std::uint64_t>(p);
    TrainingSet data = make_training_set(training, method, spec.decompose, train.seed);
    lead_grasp_labels(data, training, train.grasp_lead);
    drop_idle_samples(data, training, train.drop_idle);
    weight_grasp_frames(data, training, train.grasp_weight);
    auto policy = std::make_unique<Policy>(dims, train.seed);
    const TrainResult trained = train_policy(*policy, data, train, [&](int step, double) {
      if (progress) progress("train", static_cast<int>(run) * spec.train.steps + step, total_steps);
    });
    cell.final_loss = final_loss(trained.losses);
    cell.train_seconds = trained.seconds;
    result.train_seconds += trained.seconds;

    finish_pending();
    evaluating = std::move(policy);
    pending_cell = c;
    pending =
        std::async(std::launch::async, [&, c, p, label_seed = train.seed, net = evaluating.get()] {
          const std::int64_t rollouts_start = bus::steady_ns();
          evaluate_cell(spec, orders, demos, in_domain[p], spec.methods[c / spec.partitions],
                        label_seed, *net, encoder, result.cells[c], policy_ms_of[c]);
          return bus::seconds_since(rollouts_start);
        });
  }
  finish_pending();
  if (spec.only_cell >= 0) {
    result.cells = {result.cells[spec.only_cell]};
    policy_ms_of = {policy_ms_of[spec.only_cell]};
  }
  for (const std::vector<double>& ms : policy_ms_of) {
    result.policy_ms.insert(result.policy_ms.end(), ms.begin(), ms.end());
  }
  result.rows = summarize_cells(spec.methods, result.cells);
  result.wall_seconds = bus::seconds_since(start);
  return result;
}

}  // namespace uvd::policy
