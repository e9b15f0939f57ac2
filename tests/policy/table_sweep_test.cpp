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
  spec.demos_per_order = 4;
  spec.methods.clear();
  EXPECT_THROW(validate(spec), std::invalid_argument);
}

TEST(TableSweep, EveryOrderIsRolledOutOnceAsInDomainOrOutOfDomain) {
  SweepSpec spec;
  spec.task_set = {sim::Subtask::kLightSwitch, sim::Subtask::kMicrowave};  // 2 orders
  spec.partitions = 2;
  spec.held_out = 1;
  spec.demos_per_order = 1;
  spec.methods = {parse_label_method("final", "--methods"), parse_label_method("uvd", "--methods")};
  spec.train.steps = 2;
  spec.train.batch_size = 8;
  spec.width = spec.height = 48;
  spec.rollout_max_steps = 5;
  auto encoder = encode::make_encoder("pixel");
  int cells_done = 0;
  const SweepResult r = run_sweep(spec, *encoder, {}, [&](const SweepCell&) { ++cells_done; });
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_EQ(cells_done, 4);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].method, "final");
  EXPECT_EQ(r.demos, 4);  // per order: 1 training + 1 conditioning demonstration
  for (const SweepCell& c : r.cells) {
    EXPECT_EQ(c.in_domain.rollouts, 1) << c.method << " p" << c.partition;
    EXPECT_EQ(c.out_of_domain.rollouts, 1) << c.method << " p" << c.partition;
    ASSERT_EQ(c.training_orders.size(), 1u);
    ASSERT_EQ(c.held_out_orders.size(), 1u);
    EXPECT_NE(c.training_orders[0], c.held_out_orders[0]);
    EXPECT_EQ(c.in_domain.subtasks, 2);
  }
  EXPECT_EQ(r.cells[0].training_orders, r.cells[2].training_orders);  // same partition, 2 methods
  EXPECT_GT(r.policy_ms.size(), 0u);
}

}  // namespace
}  // namespace uvd::policy
