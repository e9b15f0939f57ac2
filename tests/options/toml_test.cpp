/// @file The TOML the option tables write is TOML, and the reader reads back what was written.

#include "daemon/options/toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

namespace uvd::options {
namespace {

std::vector<ConfigEntry> read(const std::string& text) {
  std::istringstream in(text);
  return read_config_entries(in, "f.toml");
}

// The message of the ConfigFileError reading `text` throws (empty if none).
std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ConfigFileError& e) {
    return e.what();
  }
  return "";
}

TEST(Toml, StringsEscapeQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(toml_string("plain"), "\"plain\"");
  EXPECT_EQ(toml_string("a\"b\\c"), R"("a\"b\\c")");
  EXPECT_EQ(toml_string("tab\tnew\nline\r\x01\x7f"), R"("tab\tnew\nline\r\u0001\u007F")");
  EXPECT_EQ(toml_string("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 passes through
}

TEST(Toml, EveryCharacterReadsBack) {
  std::string all;
  for (int c = 1; c < 128; ++c) all += static_cast<char>(c);
  all += "caf\xc3\xa9 # , ] [ = '";
  const auto entries = read("key = " + toml_string(all) + "  # a comment\n");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].key, "key");
  ASSERT_EQ(entries[0].values.size(), 1u);
  EXPECT_EQ(entries[0].values[0], all);
  EXPECT_FALSE(entries[0].is_array);
}

TEST(Toml, FloatsAreTomlFloatsThatReadBackExactly) {
  for (const double v : {0.08, 1.0, 100.0, 1e-6, 0.1 + 0.2, -3.0, 1e300, 5e-324}) {
    const std::string text = toml_float(v);
    EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(toml_float(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(toml_float(1.0), "1.0");
  EXPECT_EQ(toml_value(std::int64_t{-7}), "-7");
  EXPECT_EQ(toml_value(true), "true");
  EXPECT_THROW(toml_unsigned(std::numeric_limits<std::uint64_t>::max()), std::out_of_range);
}

TEST(Toml, ReadsArraysCommentsNumbersAndLiteralStrings) {
  const auto entries = read(
      "# heading\n"
      "\n"
      "list = [ \"a\", # first\n"
      "   'b,c' ,\n"
      "   \"\\u00e9\\U0001F600\", ]\n"
      "empty = []\n"
      "count = 1_000  # thousands\n"
      "rate = -2.5e-3\n"
      "on = true\r\n");
  ASSERT_EQ(entries.size(), 5u);
  EXPECT_TRUE(entries[0].is_array);
  EXPECT_EQ(entries[0].values, (std::vector<std::string>{"a", "b,c", "\xc3\xa9\xf0\x9f\x98\x80"}));
  EXPECT_EQ(entries[0].line, 3);
  EXPECT_TRUE(entries[1].is_array);
  EXPECT_TRUE(entries[1].values.empty());
  EXPECT_EQ(entries[1].line, 6);
  EXPECT_EQ(entries[2].values, std::vector<std::string>{"1000"});
  EXPECT_EQ(entries[3].values, std::vector<std::string>{"-0.0025"});
  EXPECT_EQ(entries[4].values, std::vector<std::string>{"true"});
}

TEST(Toml, RefusesWhatAnOptionCannotBeNamingFileLineAndKey) {
  EXPECT_NE(error_of("a = 1\n[section]\nb = 2\n").find("f.toml:2: 'section': tables"),
            std::string::npos);
  EXPECT_NE(error_of("a.b = 1\n").find("f.toml:1: 'a': tables and dotted keys"), std::string::npos);
  EXPECT_NE(error_of("a = {b = 1}\n").find("f.toml:1: 'a': tables"), std::string::npos);
  EXPECT_NE(error_of("x = 0\na = [1, [2]]\n").find("f.toml:2: 'a': nested arrays"),
            std::string::npos);
  EXPECT_NE(error_of("a = 1979-05-27\n").find("f.toml:1: 'a': not a string, number or boolean"),
            std::string::npos);
}

TEST(Toml, MalformedTomlIsRefusedNamingFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"a = 1\na = 2\n", "f.toml:2: "}, {"a = \"open\n", "f.toml:1: "},
      {"a = \"\\q\"\n", "f.toml:1: "},  {"a = yes\n", "f.toml:1: "},
      {"a = 01\n", "f.toml:1: "},       {"a = 1 2\n", "f.toml:1: "},
      {"= 1\n", "f.toml:1: "},          {"b = 1\na 1\n", "f.toml:2: "},
      {"b = 1\n\na =\n", "f.toml:3: "},
  };
  for (const auto& [text, prefix] : cases) {
    const std::string error = error_of(text);
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << text << " -> " << error;
    EXPECT_GT(error.size(), prefix.size()) << text << ": the reason is missing";
  }
}

}  // namespace
}  // namespace uvd::options
