/// @file The option-table machinery on a toy Config: defaults, flags with their bounds, the
/// printed configuration and --config reading it back (flags win), selecting options.

#include "daemon/options/option_table.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

namespace uvd::options {
namespace {

struct Toy {
  int count = -1;
  int max_count = -1;
  double rate = -1;
  std::uint64_t seed = 1;
  std::string name;
  std::string mode;
  bool verbose = true;
  std::vector<std::string> items{"stale"};
};

const OptionTable<Toy>& toy_table() {
  static const OptionTable<Toy> table = {
      number("count", &Toy::count, 3, 0, 10, "how many"),
      number("max-count", &Toy::max_count, 5, 0, 10, "how many at most"),
      number("rate", &Toy::rate, 0.5, 0.0, 2.0, "how fast"),
      number("seed", &Toy::seed, 7, 0, UINT64_MAX / 2, "random seed"),
      text("name", &Toy::name, "toy", "any text", "what it is called"),
      choice("mode", &Toy::mode, "fast", {"fast", "slow"}, "how it runs"),
      flag("verbose", &Toy::verbose, false, "say more"),
      list(
          "item", &Toy::items,
          [](const std::string& v) {
            if (v.find('=') == std::string::npos) throw std::invalid_argument("no '=' in " + v);
          },
          "K=V", "an entry (repeatable)"),
  };
  return table;
}

// Parses `args` for a command with the toy table; the error message, if any, in `error`.
struct Parsed {
  Toy toy;
  std::string error;
  bool print = false;
};

Parsed parse(std::vector<std::string> args) {
  Parsed parsed{default_config(toy_table()), "", false};
  CLI::App app{"toy", "toy"};
  add_options(app, parsed.toy, toy_table());
  add_config_file_options(app);
  args.insert(args.begin(), "toy");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    apply_config_file(app);
    parsed.print = print_config_requested(app);
  } catch (const CLI::ParseError& e) {
    parsed.error = e.what();
  } catch (const ConfigFileError& e) {
    parsed.error = e.what();
  }
  return parsed;
}

class OptionTableTest : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_ =
      std::filesystem::temp_directory_path() /
      ("option_table_test_" + std::to_string(::getpid()) + "_" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
};

TEST_F(OptionTableTest, DefaultsAreTheDeclaredOnes) {
  const Toy toy = default_config(toy_table());
  EXPECT_EQ(toy.count, 3);
  EXPECT_EQ(toy.rate, 0.5);
  EXPECT_EQ(toy.seed, 7u);
  EXPECT_EQ(toy.name, "toy");
  EXPECT_EQ(toy.mode, "fast");
  EXPECT_FALSE(toy.verbose);
  EXPECT_TRUE(toy.items.empty());
  for (const auto& option : toy_table())
    EXPECT_EQ(option.format_value(toy), option.default_value) << option.name;
}

TEST_F(OptionTableTest, ADefaultOutsideItsBoundsIsCaughtWhenTheTableIsBuilt) {
  EXPECT_THROW(number("count", &Toy::count, 11, 0, 10, "how many"), std::logic_error);
  EXPECT_THROW(choice("mode", &Toy::mode, "medium", {"fast", "slow"}, "how"), std::logic_error);
}

TEST_F(OptionTableTest, FlagsAreCheckedAgainstTheirBounds) {
  const Parsed ok = parse({"--count", "10", "--rate", "2", "--mode", "slow", "--verbose", "--item",
                           "a=1", "--item", "b=2"});
  ASSERT_EQ(ok.error, "");
  EXPECT_EQ(ok.toy.count, 10);
  EXPECT_EQ(ok.toy.mode, "slow");
  EXPECT_TRUE(ok.toy.verbose);
  EXPECT_EQ(ok.toy.items, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_NE(parse({"--count", "11"}).error.find("--count"), std::string::npos);
  EXPECT_NE(parse({"--rate", "-0.1"}).error.find("--rate"), std::string::npos);
  EXPECT_NE(parse({"--mode", "medium"}).error.find("--mode"), std::string::npos);
  EXPECT_NE(parse({"--item", "novalue"}).error.find("no '=' in novalue"), std::string::npos);
}

// Every comparison with NaN is false, so a plain range check lets it through.
TEST_F(OptionTableTest, NaNIsNotANumberInRange) {
  for (const char* nan : {"nan", "NaN", "-nan"})
    EXPECT_NE(
        parse({"--rate", nan}).error.find("--rate: Value " + std::string(nan) + " is not a number"),
        std::string::npos)
        << parse({"--rate", nan}).error;
  EXPECT_NE(parse({"--config", write("rate = nan\n")}).error.find(path_.string() + ":1: --rate"),
            std::string::npos);
  EXPECT_EQ(parse({"--rate", "1.5"}).error, "");
}

TEST_F(OptionTableTest, PrintedConfigIsDocumentedAndReadsBack) {
  const Parsed given = parse({"--count", "4", "--rate", "0.1", "--seed", "9223372036854775807",
                              "--name", "a\"b\\c # d, e", "--verbose", "--item", "k=\"v\""});
  ASSERT_EQ(given.error, "");
  const std::string printed = format_config("toy", toy_table(), given.toy);
  EXPECT_EQ(printed.rfind("# toy effective configuration", 0), 0u) << printed;
  EXPECT_NE(printed.find("\n# how many ([0, 10])\ncount = 4\n"), std::string::npos) << printed;
  EXPECT_NE(printed.find("\nname = \"a\\\"b\\\\c # d, e\"\n"), std::string::npos) << printed;
  EXPECT_NE(printed.find("\nitem = [\"k=\\\"v\\\"\"]\n"), std::string::npos) << printed;

  const Parsed back = parse({"--config", write(printed)});
  ASSERT_EQ(back.error, "");
  EXPECT_EQ(format_config("toy", toy_table(), back.toy), printed);
  EXPECT_EQ(back.toy.name, "a\"b\\c # d, e");
  EXPECT_EQ(back.toy.seed, 9223372036854775807u);
  EXPECT_TRUE(back.toy.verbose);

  const Toy defaults = default_config(toy_table());
  const std::string printed_defaults = format_config("toy", toy_table(), defaults);
  EXPECT_NE(printed_defaults.find("\nitem = []\n"), std::string::npos);
  const Parsed defaults_back = parse({"--config", write(printed_defaults)});
  ASSERT_EQ(defaults_back.error, "");
  EXPECT_EQ(format_config("toy", toy_table(), defaults_back.toy), printed_defaults);
}

TEST_F(OptionTableTest, FlagsWinOverTheFile) {
  const std::string file = write("count = 8\nverbose = true\nitem = [\"f=1\"]\n");
  const Parsed parsed = parse({"--config", file, "--count", "2", "--item", "c=1"});
  ASSERT_EQ(parsed.error, "");
  EXPECT_EQ(parsed.toy.count, 2);
  EXPECT_TRUE(parsed.toy.verbose);
  EXPECT_EQ(parsed.toy.items, std::vector<std::string>{"c=1"});
  EXPECT_FALSE(parsed.print);
  EXPECT_TRUE(parse({"--config", file, "--print-config"}).print);
}

TEST_F(OptionTableTest, BadFilesNameTheFileLineAndOption) {
  const std::string file = path_.string();
  EXPECT_EQ(parse({"--config", write("count = 4\n\ncount2 = 1\n")}).error,
            file + ":3: unknown option 'count2'");
  EXPECT_NE(parse({"--config", write("\ncount = 11\n")}).error.find(file + ":2: --count"),
            std::string::npos);
  EXPECT_NE(parse({"--config", write("item = [\"x\"]\n")}).error.find("no '=' in x"),
            std::string::npos);
  EXPECT_EQ(parse({"--config", write("count = [1, 2]\n")}).error,
            file + ":1: count takes one value, not an array");
  EXPECT_NE(parse({"--config", write("count = \"many\"\n")}).error.find(file + ":1: --count"),
            std::string::npos);
  EXPECT_EQ(parse({"--config", write("config = \"other.toml\"\n")}).error,
            file + ":1: unknown option 'config'");
  // Issue 22: `min_interval` in a uvdd config said only "unknown option".
  EXPECT_EQ(parse({"--config", write("max_count = 4\n")}).error,
            file +
                ":1: unknown option 'max_count' (did you mean 'max-count'? keys are spelled as "
                "the long flags)");
  EXPECT_EQ(parse({"--config", write("print_config = true\n")}).error,
            file + ":1: unknown option 'print_config'");  // not an option a file may set
  EXPECT_NE(parse({"--config", write("[toy]\n")}).error.find(file + ":1: 'toy': tables"),
            std::string::npos);
  EXPECT_NE(parse({"--config", "/nonexistent/x.toml"}).error.find("cannot read"),
            std::string::npos);
}

TEST_F(OptionTableTest, ACommandTakesTheOptionsItNames) {
  const OptionTable<Toy> picked = select_options(toy_table(), {"mode", "count"});
  ASSERT_EQ(picked.size(), 2u);
  EXPECT_EQ(picked[0].name, "mode");
  EXPECT_EQ(picked[1].name, "count");
  EXPECT_THROW(select_options(toy_table(), {"nope"}), std::logic_error);
  const OptionTable<Toy> joined = join_tables<Toy>({picked, {toy_table()[0]}});
  ASSERT_EQ(joined.size(), 3u);
  EXPECT_EQ(joined[2].name, "count");
}

}  // namespace
}  // namespace uvd::options
