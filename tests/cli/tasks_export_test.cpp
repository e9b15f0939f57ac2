/// @file `uvd tasks export`: the real binary on a task file written by uvdd's TaskStore; the
/// files it writes are read back in C++ and by NumPy.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "daemon/io/npy.h"
#include "daemon/uvdd/task_store.h"
#include "proto_lcm/image_codec.h"

namespace uvd {
namespace {

namespace fs = std::filesystem;

// Runs a shell command; returns its exit code and stdout+stderr.
std::pair<int, std::string> run(const std::string& command) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

class TasksExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("uvd_tasks_export_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    // A task as uvdd stores it: 30 frames of 8-d embeddings, subgoals at rows 9 and 29, frames
    // 12..14 missing (so frame indices differ from rows), real JPEG thumbnails.
    uvd::task_t t{};
    t.created_utime = 1765800000000000;
    t.id = "pick-1";
    t.encoder = "pixel:8";
    t.min_interval = 3;
    t.gamma = 0.08;
    t.normalize = true;
    t.num_frames = 30;
    t.dim = 8;
    for (int r = 0; r < 30; ++r) {
      std::vector<float> row(8);
      for (int d = 0; d < 8; ++d) row[d] = static_cast<float>(r) + 0.125f * static_cast<float>(d);
      t.embeddings.push_back(row);
      t.frame_indices.push_back(r < 12 ? r : r + 3);
      t.labels.push_back(r <= 9 ? 0 : 1);
    }
    t.num_subgoals = 2;
    t.subgoals = {9, 29};
    t.budgets = {10, 20};
    for (int k = 0; k < 2; ++k)
      t.thumbnails.push_back(
          proto::encode(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 + 100 * k, 90, 200)),
                        uvd::image_data_t::ENCODING_JPEG));
    t.missing_frames = {12, 13, 14};
    t.num_missing = 3;
    uvdd::TaskStore(dir_ / "data").put(t);
    task_ = t;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  std::string uvd(const std::string& args) const {
    return std::string(UVD_CLI) + " tasks export " + args + " --data-dir " +
           (dir_ / "data").string();
  }

  fs::path dir_;
  uvd::task_t task_;
};

TEST_F(TasksExport, WritesEveryFrameLabelSubgoalAndThumbnail) {
  const fs::path out = dir_ / "export";
  const auto [rc, text] = run(uvd("pick-1 --out " + out.string()));
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("embeddings.npy (30 x 8)"), std::string::npos) << text;

  const auto embeddings =
      std::get<Embeddings>(io::read_embeddings_npy((out / "embeddings.npy").string()));
  ASSERT_EQ(embeddings.rows(), 30);
  ASSERT_EQ(embeddings.cols(), 8);
  for (int r = 0; r < 30; ++r)
    for (int d = 0; d < 8; ++d)
      ASSERT_EQ(embeddings(r, d), task_.embeddings[r][d]) << r << "," << d;
  const auto labels = io::read_int_vector_npy((out / "labels.npy").string());
  EXPECT_EQ(std::vector<int>(labels.begin(), labels.end()), task_.labels);
  const auto frames = io::read_int_vector_npy((out / "frame_indices.npy").string());
  EXPECT_EQ(std::vector<int>(frames.begin(), frames.end()), task_.frame_indices);

  std::ifstream json_file(out / "task.json");
  const nlohmann::json json = nlohmann::json::parse(json_file);
  EXPECT_EQ(json.at("id"), "pick-1");
  EXPECT_EQ(json.at("encoder"), "pixel:8");
  EXPECT_EQ(json.at("subgoals"), (std::vector<int>{9, 29}));
  EXPECT_EQ(json.at("subgoal_frames"), (std::vector<int>{9, 32}));
  EXPECT_EQ(json.at("budgets"), (std::vector<int>{10, 20}));
  EXPECT_EQ(json.at("missing_frames"), (std::vector<int>{12, 13, 14}));
  EXPECT_EQ(json.at("params").at("min_interval"), 3);
  EXPECT_TRUE(json.at("params").at("window").is_null());
  // A JSON boolean, as in every other JSON of uvd (issue 22: it was written as 0).
  EXPECT_EQ(json.at("params").at("normalize"), true);
  EXPECT_TRUE(json.at("params").at("normalize").is_boolean());
  ASSERT_EQ(json.at("thumbnails").size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const cv::Mat png = cv::imread((out / json.at("thumbnails")[k].get<std::string>()).string());
    ASSERT_FALSE(png.empty()) << k;
    EXPECT_EQ(png.cols, 64);
    EXPECT_EQ(png.rows, 48);
  }

  // What a NumPy user does.
  const auto [py_rc, py] =
      run("cd " + out.string() +
          " && /usr/bin/python3 -c \"import numpy as np; e = np.load('embeddings.npy'); "
          "l = np.load('labels.npy'); print(e.shape, e.dtype, l.dtype, "
          "e[29, 7], l.sum())\"");
  ASSERT_EQ(py_rc, 0) << py;
  EXPECT_EQ(py, "(30, 8) float32 int32 29.875 20\n");
}

TEST_F(TasksExport, UnknownOrBadIdsExitTwoNamingTheProblem) {
  auto [rc, text] = run(uvd("no-such --out " + (dir_ / "x").string()));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("task 'no-such': no "), std::string::npos) << text;
  EXPECT_NE(text.find("is --data-dir"), std::string::npos) << text;
  std::tie(rc, text) = run(uvd("../etc --out " + (dir_ / "x").string()));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("ID: "), std::string::npos) << text;
  // A corrupt file is named with the reason.
  std::ofstream(dir_ / "data" / "tasks" / "cut.task") << "not a task";
  std::tie(rc, text) = run(uvd("cut --out " + (dir_ / "x").string()));
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("cut.task: not a uvd.task_t file"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir_ / "x" / "task.json"));
}

// Writes `t` as task file ID.task of the fixture's data directory without any check.
void write_unchecked(const fs::path& data, const uvd::task_t& t) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(t.getEncodedSize()));
  t.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  std::ofstream(data / "tasks" / (t.id + ".task"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// A task file whose encoder is not text (byte 0xFF) is refused naming the file and the field;
// before, it was exported (and its task.json written with the raw byte).
TEST_F(TasksExport, AFileWithAnUnprintableEncoderIsRefusedByName) {
  uvd::task_t bad = task_;
  bad.id = "bad";
  bad.encoder =
      "pix\xff"
      "el";
  write_unchecked(dir_ / "data", bad);
  const auto [rc, text] = run(uvd("bad --out " + (dir_ / "x").string()));
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("bad.task: encoder: byte 3 (0xff) is not valid UTF-8"), std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(dir_ / "x" / "task.json"));
  // The good task next to it is exported.
  EXPECT_EQ(run(uvd("pick-1 --out " + (dir_ / "y").string())).first, 0);
}

// A "thumbnail" of 36 Mpx (a small PNG of one colour) is refused before anything is written:
// before, it was decoded and written (16 s and 299 MB for a JPEG of that size).
TEST_F(TasksExport, AThumbnailBeyondTheCapIsRefused) {
  uvd::task_t big = task_;
  big.id = "big";
  big.thumbnails[1] = proto::encode(cv::Mat(6000, 6000, CV_8UC3, cv::Scalar(0, 0, 0)),
                                    uvd::image_data_t::ENCODING_PNG);
  write_unchecked(dir_ / "data", big);
  const auto [rc, text] = run(uvd("big --out " + (dir_ / "x").string()));
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("task 'big': thumbnails[1]: "), std::string::npos) << text;
  EXPECT_NE(text.find("exceeds the cap of 1048576"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(dir_ / "x" / "thumbnails" / "subgoal_001.png"));
  EXPECT_FALSE(fs::exists(dir_ / "x" / "task.json"));
}

}  // namespace
}  // namespace uvd
