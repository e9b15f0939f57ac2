#pragma once
/// @file The paper's Table I in our kitchen: in-domain and out-of-domain success and completion
/// of goal-conditioned policies trained with each goal-label method, over partition seeds.
///
/// Protocol (paper section 4): every order of a task set (4 subtasks: 24 orders); per partition
/// seed, `held_out` orders are out-of-domain and the rest train; `demos_per_order` scripted
/// demonstrations of each training order are the training data. Every order also has one
/// conditioning demonstration (never trained on). A rollout of order o starts from a new
/// initial state and follows the conditioning demonstration of o: its subgoals under the
/// method (final: its last frame; uvd: its UVD decomposition; ...), by goal relaying. In-domain
/// = training orders, out-of-domain = held-out ones. The same rollout initial states serve
/// every method and partition (a paired comparison).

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
  int rollouts_per_order = 1;        ///< Rollouts per order, model and partition.
  std::vector<LabelMethod> methods;  ///< Rows of the table.
  TrainOptions train;                ///< Optimisation (its seed is offset per partition).
  DecomposeParams decompose;         ///< UVD labels and UVD subgoals (uvdd's defaults).
  RelayParams relay;                 ///< Goal relay (uvdd's defaults).
  sim::ExpertParams expert;          ///< The demonstrator's timing.
  int width = 224;                   ///< Camera image size.
  int height = 224;                  ///< Camera image size.
  int demo_max_steps = 900;          ///< Step limit of a demonstration.
  int rollout_max_steps = 600;       ///< Step limit of a rollout.
  std::uint64_t seed = 0;            ///< Base of every seed (demos, partitions, rollouts).
};

/// Throws std::invalid_argument naming the field for an impossible spec.
void validate(const SweepSpec& spec);

/// One method trained and evaluated on one partition.
struct SweepCell {
  std::string method;                        ///< LabelMethod::name().
  int partition = 0;                         ///< Partition index.
  std::vector<std::string> training_orders;  ///< In-domain orders.
  std::vector<std::string> held_out_orders;  ///< Out-of-domain orders.
  RolloutTally in_domain;                    ///< Rollouts of training orders.
  RolloutTally out_of_domain;                ///< Rollouts of held-out orders.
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
  MeanStd id_success, id_completion, ood_success, ood_completion;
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
/// encode() calls (every encoder does).
SweepResult run_sweep(const SweepSpec& spec, encode::Encoder& encoder,
                      const SweepProgress& progress = {}, const CellDone& cell_done = {});

}  // namespace uvd::policy
