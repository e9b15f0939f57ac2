#pragma once
/// @file The paper's Table I in our kitchen: in-domain and out-of-domain success and completion
/// of goal-conditioned policies trained with each goal-label method, over partition seeds.
///
/// Protocol (paper section 4): every order of a task set (4 subtasks: 24 orders); per partition
/// seed, `held_out` orders are out-of-domain and the rest train; `demos_per_order` scripted
/// demonstrations of each order are recorded, and those of the training orders are the
/// training data. In-domain = training orders, out-of-domain = held-out ones.
///
/// Rollouts, two protocols:
/// - The authors' (zcczhang/UVD; the main columns): rollout k of order o starts from the initial
///   state of demonstration k of o and follows that demonstration's subgoals under the method
///   (final: its last frame; uvd: its UVD decomposition; ...) by goal relaying, so every subgoal
///   image shows the scene the policy acts in. For in-domain orders these demonstrations are
///   training data (as in the authors' rollout set); for held-out ones they were never trained on.
/// - New initial states (the extra columns, harder): rollouts of order o start from states no
///   demonstration started from and follow o's conditioning demonstration (never trained on).
/// The same rollout initial states serve every method and partition (a paired comparison).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clients/policy/goal_labels.h"
#include "clients/policy/rollout.h"
#include "clients/policy/trainer.h"
#include "daemon/core/decompose.h"
#include "daemon/core/goal_relay.h"
#include "daemon/encode/encoder.h"
#include "sim/expert.h"
#include "sim/subtask.h"

namespace uvd::policy {

/// What to run.
struct SweepSpec {
  std::vector<sim::Subtask> task_set = sim::default_task_set();  ///< Its orders are the tasks.
  int partitions = 3;                ///< Partition seeds (each trains every method once).
  int held_out = 8;                  ///< Out-of-domain orders per partition.
  int demos_per_order = 4;           ///< Training demonstrations per training order.
  int rollouts_per_order = 3;        ///< Authors' protocol: rollouts per order (<= demos).
  int new_start_rollouts = 1;        ///< New initial states: rollouts per order (0 = none).
  std::vector<LabelMethod> methods;  ///< Rows of the table.
  TrainOptions train;                ///< Optimisation (its seed is offset per partition).
  DecomposeParams decompose;         ///< UVD labels and UVD subgoals (uvdd's defaults).
  RelayParams relay;                 ///< Goal relay (uvdd's defaults).
  sim::ExpertParams expert;          ///< The demonstrator's timing.
  double dart_noise = 0;             ///< Training demonstrations' DART noise (EpisodeSpec).
  int width = 224;                   ///< Camera image size.
  int height = 224;                  ///< Camera image size.
  int demo_max_steps = 900;          ///< Step limit of a demonstration.
  int rollout_max_steps = 600;       ///< Step limit of a rollout.
  std::uint64_t seed = 0;            ///< Base of every seed (demos, partitions, rollouts).
  /// Run only this cell (method-major index: method c / partitions, partition c % partitions;
  /// -1 = all): one task of a job array. Its result equals the cell of a whole run.
  int only_cell = -1;
};

/// Number of cells of a sweep: methods x partitions.
int cell_count(const SweepSpec& spec);

/// Throws std::invalid_argument naming the field for an impossible spec.
void validate(const SweepSpec& spec);

/// One rollout of a cell.
struct SweepRollout {
  int order = 0;              ///< Index into all_orders(task_set).
  std::uint64_t seed = 0;     ///< Initial state.
  bool new_start = false;     ///< From a new initial state (else from its demonstration's).
  int completed = 0;          ///< Subtasks completed.
  int steps = 0;              ///< Control steps taken.
  std::vector<int> subgoals;  ///< Frames of its conditioning demonstration it relayed through.
};

/// One method trained and evaluated on one partition.
struct SweepCell {
  std::string method;                        ///< LabelMethod::name().
  int partition = 0;                         ///< Partition index.
  std::vector<std::string> training_orders;  ///< In-domain orders.
  std::vector<std::string> held_out_orders;  ///< Out-of-domain orders.
  RolloutTally in_domain;                    ///< Training orders, from their demos' starts.
  RolloutTally out_of_domain;                ///< Held-out orders, from their demos' starts.
  RolloutTally in_domain_new;                ///< Training orders, from new initial states.
  RolloutTally out_of_domain_new;            ///< Held-out orders, from new initial states.
  std::vector<SweepRollout> rollouts;        ///< Every rollout, in the order they ran.
  double final_loss = 0;                     ///< Training loss at the end.
  double train_seconds = 0;                  ///< Optimisation wall time.
};

/// Mean and standard deviation (population, over partitions) of one metric.
struct MeanStd {
  double mean = 0;
  double std = 0;
};

/// One row of the table: a method over all partitions.
struct SweepRow {
  std::string method;
  MeanStd id_success, id_completion, ood_success, ood_completion;  ///< Authors' protocol.
  MeanStd id_new_success, id_new_completion;    ///< New initial states, in-domain.
  MeanStd ood_new_success, ood_new_completion;  ///< New initial states, out-of-domain.
};

/// Everything a sweep measured.
struct SweepResult {
  std::vector<SweepCell> cells;   ///< Method-major, then partition.
  std::vector<SweepRow> rows;     ///< One per method, in spec order.
  int demos = 0;                  ///< Demonstrations recorded (training + conditioning).
  int failed_demos = 0;           ///< Of those, demos where the expert failed (not used).
  int demo_frames = 0;            ///< Frames recorded.
  double demo_seconds = 0;        ///< Recording and embedding.
  double train_seconds = 0;       ///< All optimisation.
  double rollout_seconds = 0;     ///< All rollouts.
  double wall_seconds = 0;        ///< The whole sweep.
  std::vector<double> policy_ms;  ///< Per-action policy forward times (all rollouts).
};

/// The rows of the table: per method of `methods`, mean and std over its cells in `cells`.
std::vector<SweepRow> summarize_cells(const std::vector<LabelMethod>& methods,
                                      const std::vector<SweepCell>& cells);

/// Reports progress: phase ("demos" or "train"), done and total units of that phase.
using SweepProgress = std::function<void(const std::string& phase, int done, int total)>;

/// The indices (into all_orders(task_set)) of the training orders of partition `partition`:
/// all but `held_out` of `num_orders`, drawn from `seed`, sorted.
std::vector<int> training_order_indices(int num_orders, int held_out, std::uint64_t seed,
                                        int partition);

/// Called (on the calling thread) as soon as a cell's rollouts are done.
using CellDone = std::function<void(const SweepCell& cell)>;

/// Runs the sweep in-process (the same rollout code as `uvd-policy evaluate`). Progress reports
/// "demos" (demonstrations recorded) and then "train" (optimiser steps over all cells); a cell's
/// rollouts run on a second thread while the next cell trains. `encoder` must allow concurrent
/// encode() calls (every encoder does). With a `subgoal_encoder`, UVD (labels and rollout
/// subgoals) decomposes that encoder's embeddings of each demonstration, while the policy sees
/// `encoder`'s (as `uvd-policy train --subgoal-encoder`); the other methods do not use it.
SweepResult run_sweep(const SweepSpec& spec, encode::Encoder& encoder,
                      const SweepProgress& progress = {}, const CellDone& cell_done = {},
                      encode::Encoder* subgoal_encoder = nullptr);

}  // namespace uvd::policy
