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

// Strings read from task files and messages are shown on terminals, in JSON and in log lines:
// only valid UTF-8 without control characters is text, and anything else is printed escaped.
TEST(PrintableText, InvalidUtf8AndControlCharactersAreRefusedAndEscaped) {
  EXPECT_FALSE(printable_text_problem("pixel:4eb67b6dec6470fe", 256));
  EXPECT_FALSE(printable_text_problem("dinov2 ViT-L/14 \xc3\xa9t\xc3\xa9 \xe2\x9c\x93", 256));
  EXPECT_FALSE(printable_text_problem("", 256));
  const auto ff = printable_text_problem(
      "pix\xff"
      "el",
      256);
  ASSERT_TRUE(ff);
  EXPECT_EQ(*ff, "byte 3 (0xff) is not valid UTF-8");
  EXPECT_TRUE(printable_text_problem("x\nfake line", 256));
  EXPECT_TRUE(printable_text_problem("\x1b[2J", 256));
  EXPECT_TRUE(
      printable_text_problem("\xc2\x9b"
                             "2J",
                             256));                          // C1 CSI, as UTF-8
  EXPECT_TRUE(printable_text_problem("\xc0\xae", 256));      // overlong '.'
  EXPECT_TRUE(printable_text_problem("\xed\xa0\x80", 256));  // a surrogate
  EXPECT_TRUE(printable_text_problem("\xe2\x9c", 256));      // truncated
  EXPECT_TRUE(printable_text_problem(std::string(257, 'a'), 256));

  EXPECT_EQ(escape_unprintable("cam-0 \xc3\xa9"), "cam-0 \xc3\xa9");
  EXPECT_EQ(escape_unprintable("x\n2026 fake"), "x\\x0a2026 fake");
  EXPECT_EQ(escape_unprintable("\x1b]0;t\x07"), "\\x1b]0;t\\x07");
  EXPECT_EQ(escape_unprintable("a\xff\\"), "a\\xff\\\\");
  EXPECT_EQ(escape_unprintable("\xc2\x9b"), "\\xc2\\x9b");
}

}  // namespace
}  // namespace uvd::proto
