/// @file End-to-end tests of `uvd decompose` and `uvd synth`: the real binary on real files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "daemon/core/decompose.h"
#include "daemon/io/npy.h"
#include "tests/cli/run_uvd.h"

namespace uvd {
namespace {

namespace fs = std::filesystem;

using testing::Result;

class DecomposeCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uvd_cli_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs `uvd ARGS` (with `env` assignments before it).
  Result uvd(const std::string& args, const std::string& env = "") const {
    return testing::run_uvd(args, path("stderr.txt"), env);
  }

  fs::path dir_;
};

TEST_F(DecomposeCommandTest, JsonMatchesTheCoreAndLabelsRelabelEveryFrame) {
  ASSERT_EQ(uvd("synth --out " + path("e.npy") + " --subtasks 5 --seed 3").exit_code, 0);
  const Result r =
      uvd("decompose --embeddings " + path("e.npy") + " --json - --labels " + path("labels.npy"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto json = nlohmann::json::parse(r.out);
  const auto embeddings = std::get<Embeddings>(io::read_embeddings_npy(path("e.npy")));
  const std::vector<int> expected = decompose(embeddings, DecomposeParams{});
  EXPECT_EQ(json.at("subgoals").get<std::vector<int>>(), expected);
  EXPECT_EQ(json.at("budgets").get<std::vector<int>>(), budgets(expected));
  EXPECT_EQ(json.at("num_frames"), embeddings.rows());
  EXPECT_EQ(json.at("dim"), embeddings.cols());
  EXPECT_EQ(json.at("params").at("min_interval"), 18);
  EXPECT_EQ(json.at("params").at("method"), "uvd");
  EXPECT_GE(json.at("timing_ms").at("decompose").get<double>(), 0.0);
  std::vector<int> labels;
  for (auto v : io::read_int_vector_npy(path("labels.npy"))) labels.push_back(int(v));
  EXPECT_EQ(labels, relabel(expected, int(embeddings.rows())));
}

// Reads a CSV file into rows of cells.
std::vector<std::vector<std::string>> read_csv(const std::string& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells(1);
    for (const char c : line) {
      if (c == ',')
        cells.emplace_back();
      else
        cells.back() += c;
    }
    rows.push_back(cells);
  }
  return rows;
}

// HH:MM:SS.mmm, computed here independently of the CLI.
std::string timecode_of(double seconds) {
  const long ms = std::lround(seconds * 1000);
  char text[32];
  std::snprintf(text, sizeof text, "%02ld:%02ld:%02ld.%03ld", ms / 3600000, ms / 60000 % 60,
                ms / 1000 % 60, ms % 1000);
  return text;
}

TEST_F(DecomposeCommandTest, CsvListsEverySegmentWithItsFramesTimesAndBudget) {
  ASSERT_EQ(uvd("synth --out " + path("e.npy") + " --subtasks 5 --seed 3").exit_code, 0);
  const auto embeddings = std::get<Embeddings>(io::read_embeddings_npy(path("e.npy")));
  const std::vector<int> expected = decompose(embeddings, DecomposeParams{});
  ASSERT_GE(expected.size(), 3u);

  // No frame times: the time cells are empty.
  ASSERT_EQ(uvd("decompose --embeddings " + path("e.npy") + " --csv " + path("a.csv")).exit_code,
            0);
  auto rows = read_csv(path("a.csv"));
  ASSERT_EQ(rows.size(), expected.size() + 1);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"segment", "start_frame", "end_frame", "start_time_s",
                                      "end_time_s", "budget", "start_timecode", "end_timecode"}));
  const std::vector<int> b = budgets(expected);
  int start = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(rows[k + 1], (std::vector<std::string>{std::to_string(k), std::to_string(start),
                                                     std::to_string(expected[k]), "", "",
                                                     std::to_string(b[k]), "", ""}))
        << k;
    EXPECT_EQ(expected[k] - start + 1, b[k]);
    start = expected[k] + 1;
  }

  // With the sidecar uvd embed writes: its frame times where known, else index / fps.
  nlohmann::json times = nlohmann::json::array();
  for (int i = 0; i < embeddings.rows(); ++i)
    times.push_back(i == 0 ? nlohmann::json(nullptr) : nlohmann::json(0.5 + i * 0.04));
  std::ofstream(path("e.encoder.json")) << nlohmann::json({{"fps", 25.0}, {"times_s", times}});
  ASSERT_EQ(uvd("decompose --embeddings " + path("e.npy") + " --csv " + path("b.csv")).exit_code,
            0);
  rows = read_csv(path("b.csv"));
  ASSERT_EQ(rows.size(), expected.size() + 1);
  EXPECT_EQ(rows[1][3], "0.000000");  // frame 0 has no time: 0 / 25
  EXPECT_NEAR(std::stod(rows[1][4]), 0.5 + expected[0] * 0.04, 1e-9);
  EXPECT_NEAR(std::stod(rows[2][3]), 0.5 + (expected[0] + 1) * 0.04, 1e-9);
  EXPECT_EQ(rows[1][6], "00:00:00.000");
  EXPECT_EQ(rows[1][7], timecode_of(0.5 + expected[0] * 0.04));

  // '-': the same CSV on standard output, and nothing else there.
  const Result r = uvd("decompose --embeddings " + path("e.npy") + " --csv -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream b_csv(path("b.csv"));
  EXPECT_EQ(r.out, std::string(std::istreambuf_iterator<char>(b_csv), {}));
  EXPECT_EQ(uvd("decompose --embeddings " + path("e.npy") + " --csv - --json -").exit_code, 2);

  EXPECT_EQ(uvd("decompose --embeddings " + path("e.npy") + " --csv /no/such/dir/x.csv").exit_code,
            2);
}

TEST_F(DecomposeCommandTest, ParametersReachTheCore) {
  ASSERT_EQ(uvd("synth --out " + path("e.npy") + " --subtasks 6 --seed 9").exit_code, 0);
  const auto embeddings = std::get<Embeddings>(io::read_embeddings_npy(path("e.npy")));
  DecomposeParams params;
  params.min_interval = 5;
  params.gamma = 0.3;
  params.window = 70;
  params.normalize = true;
  const Result r =
      uvd("decompose --embeddings " + path("e.npy") +
          " --min-interval 5 --gamma 0.3 --window 70 --normalize --json " + path("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("out.json"));
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json.at("subgoals").get<std::vector<int>>(), decompose(embeddings, params));
  EXPECT_EQ(json.at("params").at("window"), 70);
  EXPECT_EQ(json.at("params").at("normalize"), true);
}

TEST_F(DecomposeCommandTest, AcceptsFloat64) {
  Eigen::MatrixXd values = Eigen::MatrixXd::Random(120, 3);
  EmbeddingsD e = values;
  io::write_npy(path("d.npy"), e.data(), {120, 3});
  const Result r = uvd("decompose --embeddings " + path("d.npy") + " --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("subgoals").get<std::vector<int>>(),
            decompose(e, DecomposeParams{}));
}

TEST_F(DecomposeCommandTest, BaselineMethods) {
  ASSERT_EQ(uvd("synth --out " + path("e.npy")).exit_code, 0);
  auto subgoals = [&](const std::string& method) {
    const Result r =
        uvd("decompose --embeddings " + path("e.npy") + " --json - --method " + method);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out).at("subgoals").get<std::vector<int>>();
  };
  EXPECT_EQ(subgoals("final"), std::vector<int>{239});
  EXPECT_EQ(subgoals("equal:4"), (std::vector<int>{59, 119, 179, 239}));
  EXPECT_EQ(subgoals("uniform:100"), (std::vector<int>{99, 199, 239}));
  EXPECT_EQ(subgoals("near:100"), subgoals("uniform:100"));  // the old spelling, an alias
  EXPECT_EQ(subgoals("random:5:1"), subgoals("random:5:1"));
  EXPECT_EQ(subgoals("random:5:1").size(), 5u);
}

TEST_F(DecomposeCommandTest, BadInputExitsTwoWithAClearMessage) {
  ASSERT_EQ(uvd("synth --out " + path("e.npy")).exit_code, 0);
  auto expect_rejected = [&](const std::string& args, const std::string& fragment) {
    const Result r = uvd(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << " -> " << r.err;
  };
  expect_rejected("decompose", "--embeddings");
  expect_rejected("decompose --embeddings " + path("nope.npy"), "nope.npy");
  expect_rejected("decompose --embeddings " + path("e.npy") + " --method equal:0", "--method");
  expect_rejected("decompose --embeddings " + path("e.npy") + " --method magic", "--method");
  expect_rejected("decompose --embeddings " + path("e.npy") + " --gamma -1", "--gamma");
  // The core's bounds (DecomposeParams::k*Range), as in uvdd and uvd-sim.
  expect_rejected("decompose --embeddings " + path("e.npy") + " --gamma 9e-7", "--gamma");
  expect_rejected("decompose --embeddings " + path("e.npy") + " --min-interval 1000001",
                  "--min-interval");
  EXPECT_EQ(
      uvd("decompose --embeddings " + path("e.npy") + " --min-interval 0 --window 0").exit_code, 0);
  const auto size = fs::file_size(path("e.npy"));
  fs::copy_file(path("e.npy"), path("cut.npy"));
  fs::resize_file(path("cut.npy"), size / 2);
  expect_rejected("decompose --embeddings " + path("cut.npy"), "truncated");
  Embeddings bad = Embeddings::Ones(50, 4);
  bad(31, 1) = std::nanf("");
  io::write_embeddings_npy(path("nan.npy"), bad);
  expect_rejected("decompose --embeddings " + path("nan.npy"), "frame 31");
  // A still image is not a one-frame video (issue 22, part 6).
  std::ofstream(path("kitchen.png")) << "\x89PNG";
  expect_rejected("decompose --video " + path("kitchen.png"), "is an image, not a video");
  io::write_embeddings_npy(path("empty.npy"), Embeddings(0, 4));
  expect_rejected("decompose --embeddings " + path("empty.npy"), "L = 0");
}

// Sizes no computer holds: the allocation fails, and uvd says so and exits non-zero instead of
// aborting. AddressSanitizer reports such an allocation instead of failing it unless told to
// behave like malloc.
TEST_F(DecomposeCommandTest, SynthTooLargeForMemoryExitsWithAMessage) {
  const Result r = uvd("synth --out " + path("huge.npy") +
                           " --subtasks 100000 --frames-per-subtask 10000000 --dim 65536",
                       "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("uvd: error: out of memory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("huge.npy")));
}

}  // namespace
}  // namespace uvd
