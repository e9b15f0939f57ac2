/// @file The option table drives defaults, flags, the config file, validation and
/// --print-config.

#include "daemon/uvdd/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "daemon/core/decompose.h"
#include "daemon/options/option.h"
#include "proto_lcm/lcm_url.h"

namespace uvd::uvdd {
namespace {

ParseOutcome parse(std::vector<std::string> args, std::string* out = nullptr,
                   std::string* err = nullptr) {
  args.insert(args.begin(), "uvdd");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, e;
  ParseOutcome outcome = parse_command_line(static_cast<int>(argv.size()), argv.data(), o, e);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return outcome;
}

// What uvdd runs with when given nothing is, option by option, the default the table declares
// (not just default_config() again), and the decomposition defaults are the core's.
TEST(Config, DefaultsComeFromTheTable) {
  const ParseOutcome parsed = parse({});
  ASSERT_TRUE(parsed.config);
  for (const auto& option : option_table())
    EXPECT_EQ(option.format_value(*parsed.config), option.default_value) << option.name;
  const Config& c = *parsed.config;
  EXPECT_EQ(c.lcm_url, proto::default_lcm_url());
  EXPECT_EQ(c.prefix, "UVD_");
  EXPECT_EQ(c.goal_mode, "budgeted");
  EXPECT_DOUBLE_EQ(c.epsilon, 0.2);
  EXPECT_EQ(c.delta, 3);
  const DecomposeParams core;
  EXPECT_EQ(c.min_interval, core.min_interval);
  EXPECT_EQ(c.gamma, core.gamma);
  EXPECT_EQ(c.window, core.window.value_or(0));
  EXPECT_EQ(c.normalize, core.normalize);
}

// The decomposition bounds are the core's: what uvdd accepts, decompose() accepts.
TEST(Config, DecompositionBoundsAreTheCores) {
  const auto m = DecomposeParams::kMinIntervalRange;
  const auto g = DecomposeParams::kGammaRange;
  for (const auto& [flag, value, ok] : std::vector<std::tuple<std::string, std::string, bool>>{
           {"--min-interval", std::to_string(m.lo), true},
           {"--min-interval", std::to_string(m.lo - 1), false},
           {"--min-interval", std::to_string(m.hi), true},
           {"--min-interval", std::to_string(m.hi + 1), false},
           {"--gamma", "1e-06", true},
           {"--gamma", "9e-07", false},
           {"--window", "0", true},
           {"--window", std::to_string(DecomposeParams::kWindowRange.hi + 1), false}}) {
    std::string err;
    const ParseOutcome outcome = parse({flag, value}, nullptr, &err);
    EXPECT_EQ(outcome.config.has_value(), ok) << flag << " " << value << ": " << err;
    if (!ok) {
      EXPECT_NE(err.find(flag), std::string::npos) << err;
    }
  }
  EXPECT_DOUBLE_EQ(g.lo, 1e-6);  // the literals above
}

TEST(Config, EveryOptionIsInHelpAndPrintedConfig) {
  std::string help, printed;
  EXPECT_EQ(parse({"--help"}, &help).exit_code, 0);
  EXPECT_EQ(parse({"--print-config"}, &printed).exit_code, 0);
  for (const auto& option : option_table()) {
    EXPECT_NE(help.find("--" + option.name), std::string::npos) << option.name;
    EXPECT_NE(help.find(option.doc), std::string::npos) << option.name;
    EXPECT_NE(printed.find("\n" + option.name + " = "), std::string::npos) << option.name;
  }
}

TEST(Config, FlagsAreParsedAndOutOfBoundsValuesNameTheOption) {
  const ParseOutcome ok =
      parse({"--workers", "4", "--goal-mode", "nearest", "--normalize", "--bot-core", "CAM=cam0"});
  ASSERT_TRUE(ok.config);
  EXPECT_EQ(ok.config->workers, 4);
  EXPECT_EQ(ok.config->goal_mode, "nearest");
  EXPECT_TRUE(ok.config->normalize);
  ASSERT_EQ(ok.config->bot_core.size(), 1u);

  std::string err;
  EXPECT_EQ(parse({"--workers", "0"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("--workers"), std::string::npos) << err;
  EXPECT_EQ(parse({"--goal-mode", "fastest"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("--goal-mode"), std::string::npos) << err;
  EXPECT_EQ(parse({"--bot-core", "nostream"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("CHANNEL=STREAM"), std::string::npos) << err;
  EXPECT_EQ(parse({"--bot-core", "A=x", "--bot-core", "A=y"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("mapped twice"), std::string::npos) << err;
  EXPECT_EQ(parse({"--bot-core", "UVD_FRAME=x"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("prefix"), std::string::npos) << err;
  EXPECT_EQ(parse({"--no-such-option"}, nullptr, &err).exit_code, 2);
  EXPECT_EQ(parse({"--unbound-stream-idle-timeout", "700"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("unbound-stream-idle-timeout: must not be longer than stream-idle-timeout"),
            std::string::npos)
      << err;
  EXPECT_TRUE(
      parse({"--unbound-stream-idle-timeout", "700", "--stream-idle-timeout", "700"}).config);
}

TEST(Config, ShardsNameTheirProblemAndShardZeroAnswersTheLibrary) {
  std::string err;
  EXPECT_EQ(parse({"--shard", "2/2"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("shard: '2/2': I = 2 is not in 0 .. 1"), std::string::npos) << err;
  EXPECT_EQ(parse({"--shard", "half"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("shard: 'half' is not I/N"), std::string::npos) << err;
  EXPECT_EQ(parse({"--answer-library", "maybe"}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("--answer-library"), std::string::npos) << err;

  const auto library = [](std::vector<std::string> args) {
    const ParseOutcome outcome = parse(std::move(args));
    return outcome.config && answers_library(*outcome.config);
  };
  EXPECT_TRUE(library({}));
  EXPECT_TRUE(library({"--shard", "0/3"}));
  EXPECT_FALSE(library({"--shard", "2/3"}));
  EXPECT_TRUE(library({"--shard", "2/3", "--answer-library", "yes"}));
  EXPECT_FALSE(library({"--answer-library", "no"}));
  const ParseOutcome sharded = parse({"--shard", "2/3"});
  ASSERT_TRUE(sharded.config);
  EXPECT_EQ(shard(*sharded.config).index, 2);
  EXPECT_EQ(shard(*sharded.config).count, 3);
}

TEST(Config, PrintedConfigReadsBackAndFlagsWin) {
  std::string printed;
  ASSERT_EQ(parse({"--print-config", "--workers", "3", "--prefix", "LAB_", "--bot-core", "CAM=cam0",
                   "--gamma", "0.5", "--normalize"},
                  &printed)
                .exit_code,
            0);
  const auto path = std::filesystem::temp_directory_path() / "uvdd_config_test.toml";
  std::ofstream(path) << printed;
  const ParseOutcome from_file = parse({"--config", path.string()});
  ASSERT_TRUE(from_file.config);
  EXPECT_EQ(from_file.config->workers, 3);
  EXPECT_EQ(from_file.config->prefix, "LAB_");
  EXPECT_DOUBLE_EQ(from_file.config->gamma, 0.5);
  EXPECT_TRUE(from_file.config->normalize);
  ASSERT_EQ(from_file.config->bot_core.size(), 1u);
  EXPECT_EQ(from_file.config->bot_core[0], "CAM=cam0");
  std::string reprinted;
  parse({"--config", path.string(), "--print-config"}, &reprinted);
  EXPECT_EQ(reprinted, printed);

  const ParseOutcome overridden = parse({"--config", path.string(), "--workers", "5"});
  ASSERT_TRUE(overridden.config);
  EXPECT_EQ(overridden.config->workers, 5);

  std::ofstream(path) << "workers = 99\n";
  std::string err;
  EXPECT_EQ(parse({"--config", path.string()}, nullptr, &err).exit_code, 2);
  EXPECT_NE(err.find("workers"), std::string::npos) << err;
  std::filesystem::remove(path);
}

// The file --print-config writes, read back with --config, gives the same configuration; the
// file is written under a name unique to this test.
Config read_back(const std::string& printed, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("uvdd_config_test_" + std::to_string(::getpid()) + "_" + name + ".toml");
  std::ofstream(path) << printed;
  std::string err;
  const ParseOutcome outcome = parse({"--config", path.string()}, nullptr, &err);
  std::filesystem::remove(path);
  EXPECT_TRUE(outcome.config) << err << "\n" << printed;
  return outcome.config.value_or(Config{});
}

TEST(Config, PrintedDefaultsReadBackToTheDefaults) {
  std::string printed;
  ASSERT_EQ(parse({"--print-config"}, &printed).exit_code, 0);
  EXPECT_NE(printed.find("\nbot-core = []\n"), std::string::npos) << printed;
  EXPECT_EQ(format_config(read_back(printed, "defaults")), printed);
}

TEST(Config, StringsWithQuotesAndBackslashesReadBack) {
  const std::string prefix = R"(LAB"1\)";
  const std::string data_dir = "/tmp/a \"quoted\" dir\\with # and , and\ttab";
  std::string printed;
  ASSERT_EQ(parse({"--print-config", "--prefix", prefix, "--data-dir", data_dir, "--bot-core",
                   R"(CAM"\=cam0)"},
                  &printed)
                .exit_code,
            0);
  EXPECT_NE(printed.find(R"(prefix = "LAB\"1\\")"), std::string::npos) << printed;
  const Config back = read_back(printed, "quotes");
  EXPECT_EQ(back.prefix, prefix);
  EXPECT_EQ(back.data_dir, data_dir);
  ASSERT_EQ(back.bot_core.size(), 1u);
  EXPECT_EQ(back.bot_core[0], R"(CAM"\=cam0)");
}

// Issue 23, finding 13: hostile --config values. Each is refused with exit code 2 and a short
// message naming the option and the reason (never the value itself when it is long).
struct Refusal {
  std::string toml;    // the config file
  std::string option;  // the option the message names
  std::string reason;  // and what it says
};

std::pair<ParseOutcome, std::string> parse_file(const std::string& toml,
                                                std::vector<std::string> args = {}) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("uvdd_config_test_" + std::to_string(::getpid()) + "_hostile.toml");
  std::ofstream(path) << toml;
  args.insert(args.begin(), {"--config", path.string()});
  std::string err;
  ParseOutcome outcome = parse(args, nullptr, &err);
  std::filesystem::remove(path);
  return {std::move(outcome), err};
}

TEST(Config, HostileConfigValuesAreRefusedNamingTheOption) {
  const std::string ten_mb(10'000'000, 'A');
  const std::vector<Refusal> refusals = {
      // A 10 MB prefix segfaulted at start (LCM compiling a 10 MB channel pattern); a 1,000-
      // character one started a daemon whose channels LCM refused ("channel name too long").
      {"prefix = \"" + ten_mb + "\"\n", "--prefix", "10000000 characters, over the 48"},
      {"prefix = \"" + std::string(1000, 'P') + "\"\n", "--prefix", "over the 48"},
      {"prefix = \"" + std::string(49, 'P') + "\"\n", "--prefix", "49 characters"},
      // 1e11 was accepted (OpenCV then tried to allocate 10.8 GB).
      {"stream-max-pixels = [\"cam0=100000000000\"]\n", "stream-max-pixels",
       "not a pixel count in [1, 1000000000]"},
      // file://X?mode=w overwrote file X with an LCM log.
      {"lcm-url = \"file:///tmp/x?mode=w\"\n", "lcm-url", "provider 'file://' is refused"},
      {"lcm-url = \"tcpq://127.0.0.1:7700\"\n", "lcm-url", "provider 'tcpq://' is refused"},
      {"lcm-url = \"" + ten_mb + "\"\n", "--lcm-url", "over the 4096"},
      {"data-dir = \"/" + std::string(5000, 'd') + "\"\n", "--data-dir", "5001 characters"},
      {"encoder = \"onnx:" + ten_mb + "\"\n", "--encoder", "over the 4096"},
      {"shard = \"" + ten_mb + "\"\n", "--shard", "over the 4096"},
      {"streams = [\"" + ten_mb + "\"]\n", "--streams", "over the 4096"},
      {"bot-core = [\"" + std::string(64, 'C') + "=cam0\"]\n", "bot-core",
       "channel of 64 characters, over the 63"},
  };
  for (const Refusal& r : refusals) {
    const auto [outcome, err] = parse_file(r.toml);
    EXPECT_EQ(outcome.exit_code, 2) << r.option;
    EXPECT_FALSE(outcome.config) << r.option;
    EXPECT_NE(err.find(r.option), std::string::npos) << err.substr(0, 300);
    EXPECT_NE(err.find(r.reason), std::string::npos) << err.substr(0, 300);
    EXPECT_LT(err.size(), 600u) << r.option << ": " << err.substr(0, 300);
  }
}

TEST(Config, WhatWorksIsAccepted) {
  const std::vector<std::string> accepted = {
      "prefix = \"" + std::string(48, 'P') + "\"\n",
      "stream-max-pixels = [\"cam0=1000000000\"]\n",
      "lcm-url = \"memq://\"\n",
      "lcm-url = \"udpm://239.255.76.67:7667?ttl=0\"\n",
      "bot-core = [\"" + std::string(63, 'C') + "=cam0\"]\n",
  };
  for (const std::string& toml : accepted) {
    const auto [outcome, err] = parse_file(toml);
    EXPECT_TRUE(outcome.config) << toml.substr(0, 100) << err;
  }
  // Another provider only when asked for.
  const auto [file, err] =
      parse_file("lcm-url = \"file:///tmp/x?mode=r\"\n", {"--any-lcm-provider"});
  ASSERT_TRUE(file.config) << err;
  EXPECT_EQ(file.config->lcm_url, "file:///tmp/x?mode=r");
}

// A stream queue smaller than the largest frame could never hold that frame.
TEST(Config, AStreamQueueSmallerThanTheLargestFrameIsRefused) {
  std::string err;
  const ParseOutcome outcome =
      parse({"--stream-queue-bytes", "2000000", "--max-frame-bytes", "3000000"}, nullptr, &err);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(err.find("stream-queue-bytes: 2000000 is less than max-frame-bytes = 3000000"),
            std::string::npos)
      << err;
  EXPECT_TRUE(parse({"--stream-queue-bytes", "3000000", "--max-frame-bytes", "3000000"}).config);
}

// A budget below 64 MiB holds no demo of large embeddings; 0 takes the machine's default.
TEST(Config, AMaxMemoryBelow64MiBIsRefusedAndZeroIsTheMachinesDefault) {
  std::string err;
  const ParseOutcome outcome = parse({"--max-memory", "1000000"}, nullptr, &err);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(err.find("max-memory: 1000000 bytes is less than 67108864 (64 MiB)"),
            std::string::npos)
      << err;
  EXPECT_EQ(parse({"--max-memory", "67108864"}).config->max_memory, 67108864);
  EXPECT_EQ(parse({}).config->max_memory, 0);
}

}  // namespace
}  // namespace uvd::uvdd
