/// @file The TOML the option tables write is TOML, and the reader reads back what was written.

#include "daemon/options/toml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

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
  EXPECT_EQ(entries[3].values, std::vector<std::string>{"-2.5e-3"});
  EXPECT_EQ(entries[4].values, std::vector<std::string>{"true"});
}

TEST(Toml, RejectsWhatItCannotReadNamingFileAndLine) {
  EXPECT_NE(error_of("a = 1\n[section]\n").find("f.toml:2: tables"), std::string::npos);
  EXPECT_NE(error_of("a = 1\na = 2\n").find("f.toml:2: 'a' is set twice (first on line 1)"),
            std::string::npos);
  EXPECT_NE(error_of("a = \"open\n").find("f.toml:1: unterminated string"), std::string::npos);
  EXPECT_NE(error_of("a = \"\\q\"\n").find("f.toml:1: invalid escape"), std::string::npos);
  EXPECT_NE(error_of("a = \"\\uD800\"\n").find("not a Unicode scalar value"), std::string::npos);
  EXPECT_NE(error_of("a = yes\n").find("f.toml:1: 'yes' is not a string, number or boolean"),
            std::string::npos);
  EXPECT_NE(error_of("a = 01\n").find("'01' is not"), std::string::npos);
  EXPECT_NE(error_of("a.b = 1\n").find("dotted keys"), std::string::npos);
  EXPECT_NE(error_of("a = 1 2\n").find("unexpected text after the value"), std::string::npos);
  EXPECT_NE(error_of("a = [1, [2]]\n").find("nested arrays"), std::string::npos);
  EXPECT_NE(error_of("a = \"\"\"x\"\"\"\n").find("multi-line strings"), std::string::npos);
  EXPECT_NE(error_of("= 1\n").find("expected a key"), std::string::npos);
  EXPECT_NE(error_of("a 1\n").find("expected '='"), std::string::npos);
  EXPECT_NE(error_of("a =\n").find("expected a value"), std::string::npos);
}

}  // namespace
}  // namespace uvd::options
