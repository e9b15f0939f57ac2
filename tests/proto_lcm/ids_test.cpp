#include "proto_lcm/ids.h"

#include <gtest/gtest.h>

namespace uvd::proto {
namespace {

TEST(TaskIds, PathsAndDotsAreRefused) {
  EXPECT_FALSE(task_id_problem("pick-place_1.v2"));
  EXPECT_TRUE(task_id_problem(""));
  EXPECT_TRUE(task_id_problem(".."));
  EXPECT_TRUE(task_id_problem("../etc"));
  EXPECT_TRUE(task_id_problem("a/b"));
  EXPECT_TRUE(task_id_problem(".hidden"));
  EXPECT_TRUE(task_id_problem("a b"));
  EXPECT_TRUE(task_id_problem(std::string(kMaxTaskIdLength + 1, 'a')));
  EXPECT_FALSE(task_id_problem(std::string(kMaxTaskIdLength, 'a')));
  EXPECT_TRUE(stream_id_problem(""));
  EXPECT_TRUE(stream_id_problem("cam 0"));
  EXPECT_FALSE(stream_id_problem("robot1/cam_left"));
}

}  // namespace
}  // namespace uvd::proto
