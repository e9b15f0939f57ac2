/// @file Naming proprioception entries on the command line.

#include "clients/policy/proprio_entries.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace uvd::policy {
namespace {

std::string error_of(const std::string& text) {
  try {
    proprio_entries(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ProprioEntries, NamesAndIndicesGiveIndicesInTheOrderGiven) {
  EXPECT_TRUE(proprio_entries("").empty());
  EXPECT_EQ(proprio_entries("ee_vx,ee_vy,ee_vz"), (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(proprio_entries("finger_r,0"), (std::vector<int>{7, 0}));
}

TEST(ProprioEntries, UnknownEmptyAndRepeatedEntriesAreRefusedByName) {
  const std::string unknown = error_of("ee_velocity");
  EXPECT_NE(unknown.find("--proprio-ignore: 'ee_velocity'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("ee_vx"), std::string::npos) << unknown;  // says what is known
  EXPECT_NE(error_of("ee_vx,,ee_vy").find("empty entry"), std::string::npos);
  EXPECT_NE(error_of("ee_vx,3").find("'3' is given twice"), std::string::npos);
  EXPECT_NE(error_of("-1").find("'-1'"), std::string::npos);
}

}  // namespace
}  // namespace uvd::policy
