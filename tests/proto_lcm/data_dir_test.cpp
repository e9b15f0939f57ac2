/// @file default_data_dir(): the XDG per-user data directory.

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "proto_lcm/task_file.h"

namespace uvd::proto {
namespace {

// Sets XDG_DATA_HOME and HOME for one test and restores what the environment had.
class DataDirEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"XDG_DATA_HOME", "HOME"})
      if (const char* v = std::getenv(name)) saved_[name == std::string("HOME")] = v;
  }
  void TearDown() override {
    restore("XDG_DATA_HOME", saved_[0]);
    restore("HOME", saved_[1]);
  }
  static void set(const char* name, const char* value) {
    if (value != nullptr) {
      ASSERT_EQ(setenv(name, value, 1), 0);
    } else {
      ASSERT_EQ(unsetenv(name), 0);
    }
  }

 private:
  static void restore(const char* name, const std::optional<std::string>& value) {
    if (value) {
      setenv(name, value->c_str(), 1);
    } else {
      unsetenv(name);
    }
  }
  std::optional<std::string> saved_[2];
};

TEST_F(DataDirEnvironment, XdgDataHomeThenHomeThenTheWorkingDirectory) {
  set("HOME", "/home/robot");
  set("XDG_DATA_HOME", "/data/robot");
  EXPECT_EQ(default_data_dir(), "/data/robot/uvd");
  // The XDG specification ignores a relative XDG_DATA_HOME, and so does uvd.
  set("XDG_DATA_HOME", "relative/dir");
  EXPECT_EQ(default_data_dir(), "/home/robot/.local/share/uvd");
  set("XDG_DATA_HOME", nullptr);
  EXPECT_EQ(default_data_dir(), "/home/robot/.local/share/uvd");
  set("HOME", nullptr);
  EXPECT_EQ(default_data_dir(), "uvd-data");
}

}  // namespace
}  // namespace uvd::proto
