/// @file default_lcm_url(): $LCM_DEFAULT_URL when set and not empty, else the built-in URL.

#include "proto_lcm/lcm_url.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace uvd::proto {
namespace {

// Sets or clears LCM_DEFAULT_URL for one test and restores what the environment had.
class LcmUrlEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("LCM_DEFAULT_URL")) saved_ = v;
  }
  void TearDown() override {
    if (saved_) {
      setenv("LCM_DEFAULT_URL", saved_->c_str(), 1);
    } else {
      unsetenv("LCM_DEFAULT_URL");
    }
  }

 private:
  std::optional<std::string> saved_;
};

TEST_F(LcmUrlEnvironment, TheEnvironmentWins) {
  ASSERT_EQ(setenv("LCM_DEFAULT_URL", "memq://", 1), 0);
  EXPECT_EQ(default_lcm_url(), "memq://");
  ASSERT_EQ(setenv("LCM_DEFAULT_URL", "udpm://239.255.76.68:7668?ttl=0", 1), 0);
  EXPECT_EQ(default_lcm_url(), "udpm://239.255.76.68:7668?ttl=0");
}

TEST_F(LcmUrlEnvironment, UnsetOrEmptyFallsBackToTheBuiltInUrl) {
  ASSERT_EQ(unsetenv("LCM_DEFAULT_URL"), 0);
  EXPECT_EQ(default_lcm_url(), kBuiltinLcmUrl);
  ASSERT_EQ(setenv("LCM_DEFAULT_URL", "", 1), 0);
  EXPECT_EQ(default_lcm_url(), kBuiltinLcmUrl);
}

TEST(LcmUrl, TheBuiltInUrlStaysOnThisHost) {
  EXPECT_NE(std::string(kBuiltinLcmUrl).find("ttl=0"), std::string::npos);
}

}  // namespace
}  // namespace uvd::proto
