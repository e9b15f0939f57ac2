/// @file Subtask names, task orders and their permutations.

#include "sim/subtask.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace uvd::sim {
namespace {

TEST(Subtasks, OrdersParseAndPermute) {
  EXPECT_EQ(all_orders(default_task_set()).size(), 24u);
  EXPECT_EQ(format_task_order(parse_task_order("kettle, microwave")), "kettle,microwave");
  EXPECT_THROW(parse_task_order("kettle,kettle"), std::invalid_argument);
  EXPECT_THROW(parse_task_order("oven"), std::invalid_argument);
  EXPECT_THROW(parse_task_order(""), std::invalid_argument);
  EXPECT_EQ(default_episode_id({Subtask::kMicrowave, Subtask::kKettle}, 3), "kitchen-mw-kt-s3");
}

}  // namespace
}  // namespace uvd::sim
