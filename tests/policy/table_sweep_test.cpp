/// @file The table sweep: partitions, spec checks and which orders are rolled out (table_sweep).

#include "clients/policy/table_sweep.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/encode/encoder.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

TEST(TableSweep, EachPartitionTrainsAllButTheHeldOutOrders) {
  std::set<std::vector<int>> partitions;
  for (int p = 0; p < 3; ++p) {
    const std::vector<int> train = training_order_indices(24, 8, 0, p);
    ASSERT_EQ(train.size(), 16u);
    EXPECT_TRUE(std::is_sorted(train.begin(), train.end()));
    EXPECT_EQ(std::set<int>(train.begin(), train.end()).size(), 16u);
    EXPECT_GE(train.front(), 0);
    EXPECT_LT(train.back(), 24);
    EXPECT_EQ(train, training_order_indices(24, 8, 0, p));  // seeded
    partitions.insert(train);
  }
  EXPECT_EQ(partitions.size(), 3u);  // the partitions differ
}

TEST(TableSweep, RefusesImpossibleSpecsNamingTheField) {
  SweepSpec spec;
  spec.methods = {parse_label_method("uvd", "--methods")};
  validate(spec);
  spec.held_out = 24;
  try {
    validate(spec);
    FAIL() << "24 of 24 orders held out was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("held_out"), std::string::npos) << e.what();
  }
  spec.held_out = 8;
  spec.demos_per_order = 900;  // would share seeds with the conditioning demonstrations
  EXPECT_THROW(validate(spec), std::invalid_argument);
  spec.demos_per_order = 2;  // fewer demonstrations than rollouts that start from them
  spec.rollouts_per_order = 3;
  try {
    validate(spec);
    FAIL() << "3 rollouts from 2 demonstrations' states was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rollouts_per_order"), std::string::npos) << e.what();
  }
  spec.demos_per_order = 4;
  spec.methods.clear();
  EXPECT_THROW(validate(spec), std::invalid_argument);
}

TEST(TableSweep, EveryOrderIsRolledOutFromItsDemosStartsAndFromNewStates) {
  SweepSpec spec;
  spec.task_set = {sim::Subtask::kLightSwitch, sim::Subtask::kMicrowave};  // 2 orders
  spec.partitions = 2;
  spec.held_out = 1;
  spec.demos_per_order = 2;
  spec.rollouts_per_order = 2;
  spec.new_start_rollouts = 1;
  spec.methods = {parse_label_method("final", "--methods"), parse_label_method("uvd", "--methods")};
  spec.train.steps = 2;
  spec.train.batch_size = 8;
  spec.width = spec.height = 48;
  spec.rollout_max_steps = 5;
  spec.seed = 40;
  auto encoder = encode::make_encoder("pixel");
  int cells_done = 0;
  const SweepResult r = run_sweep(spec, *encoder, {}, [&](const SweepCell&) { ++cells_done; });
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_EQ(cells_done, 4);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].method, "final");
  EXPECT_EQ(r.demos, 6);  // per order: 2 training + 1 conditioning demonstration
  for (const SweepCell& c : r.cells) {
    EXPECT_EQ(c.in_domain.rollouts, 2) << c.method << " p" << c.partition;
    EXPECT_EQ(c.out_of_domain.rollouts, 2) << c.method << " p" << c.partition;
    EXPECT_EQ(c.in_domain_new.rollouts, 1) << c.method << " p" << c.partition;
    EXPECT_EQ(c.out_of_domain_new.rollouts, 1) << c.method << " p" << c.partition;
    ASSERT_EQ(c.training_orders.size(), 1u);
    ASSERT_EQ(c.held_out_orders.size(), 1u);
    EXPECT_NE(c.training_orders[0], c.held_out_orders[0]);
    EXPECT_EQ(c.in_domain.subtasks, 4);
    // The authors' protocol starts rollout k of order o where demonstration k of o started
    // (seed + 1000 o + k); new initial states are seeds no demonstration starts from.
    std::set<std::uint64_t> own, fresh;
    for (const SweepRollout& rollout : c.rollouts) {
      (rollout.new_start ? fresh : own).insert(rollout.seed);
    }
    EXPECT_EQ(own, (std::set<std::uint64_t>{40, 41, 1040, 1041})) << c.method;
    ASSERT_EQ(fresh.size(), 2u);
    EXPECT_GE(*fresh.begin(), 40u + 1000000u);
  }
  EXPECT_EQ(r.cells[0].training_orders, r.cells[2].training_orders);  // same partition, 2 methods
  EXPECT_GT(r.policy_ms.size(), 0u);
}

TEST(TableSweep, WithoutNewStateRolloutsNoConditioningDemoIsRecorded) {
  SweepSpec spec;
  spec.task_set = {sim::Subtask::kLightSwitch, sim::Subtask::kMicrowave};
  spec.partitions = 1;
  spec.held_out = 1;
  spec.demos_per_order = 1;
  spec.rollouts_per_order = 1;
  spec.new_start_rollouts = 0;
  spec.methods = {parse_label_method("final", "--methods")};
  spec.train.steps = 1;
  spec.train.batch_size = 8;
  spec.width = spec.height = 48;
  spec.rollout_max_steps = 3;
  auto encoder = encode::make_encoder("pixel");
  const SweepResult r = run_sweep(spec, *encoder);
  EXPECT_EQ(r.demos, 2);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0].in_domain_new.rollouts + r.cells[0].out_of_domain_new.rollouts, 0);
  EXPECT_EQ(r.cells[0].rollouts.size(), 2u);
}

TEST(TableSweep, ASubgoalEncoderChangesOnlyTheUvdSubgoals) {
  SweepSpec spec;
  spec.task_set = {sim::Subtask::kLightSwitch, sim::Subtask::kMicrowave};
  spec.partitions = 1;
  spec.held_out = 1;
  spec.demos_per_order = 1;
  spec.rollouts_per_order = 1;
  spec.new_start_rollouts = 0;
  spec.methods = {parse_label_method("final", "--methods"), parse_label_method("uvd", "--methods")};
  spec.train.steps = 1;
  spec.train.batch_size = 8;
  spec.width = spec.height = 64;
  spec.rollout_max_steps = 3;
  auto pixel = encode::make_encoder("pixel");
  auto kitchen = encode::make_encoder("kitchen");
  const SweepResult plain = run_sweep(spec, *pixel);
  const SweepResult other = run_sweep(spec, *pixel, {}, {}, kitchen.get());
  ASSERT_EQ(plain.cells.size(), 2u);
  ASSERT_EQ(other.cells.size(), 2u);
  const auto subgoals = [](const SweepCell& cell) {
    std::vector<std::vector<int>> of_rollouts;
    for (const SweepRollout& r : cell.rollouts) of_rollouts.push_back(r.subgoals);
    return of_rollouts;
  };
  // final relays the last frame whatever the subgoal encoder; uvd decomposes the kitchen
  // encoder's embeddings of the same demonstrations, not the pixel ones.
  EXPECT_EQ(plain.cells[0].method, "final");
  EXPECT_EQ(subgoals(plain.cells[0]), subgoals(other.cells[0]));
  ASSERT_EQ(plain.cells[1].method, "uvd");
  EXPECT_NE(subgoals(plain.cells[1]), subgoals(other.cells[1]));
  EXPECT_EQ(plain.cells[1].rollouts.front().subgoals.back(),
            other.cells[1].rollouts.front().subgoals.back());  // both end at the last frame
}

}  // namespace
}  // namespace uvd::policy
