/// @file `uvd decompose`'s PySceneDetect-style outputs on a real video: --start/--end and
/// --frame-skip, --stats-csv, --split-video and --save-images (the real binary, real files).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "daemon/core/decompose.h"
#include "daemon/io/npy.h"
#include "tests/cli/run_uvd.h"
#include "tests/fixtures/test_media.h"

namespace uvd {
namespace {

namespace fs = std::filesystem;
using testing::Result;

constexpr int kStage = 40;  // frames per stage of the scene: 120 frames at 30 fps
constexpr double kFps = 30;

class DecomposeOutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uvd_outputs_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    ASSERT_TRUE(encode::testing::write_scene_video(path("scene.mp4"), kStage, 96, 72, kFps));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  Result uvd(const std::string& args) const { return testing::run_uvd(args, path("stderr.txt")); }
  nlohmann::json decompose_json(const std::string& args) const {
    const Result r = uvd("decompose --video " + path("scene.mp4") + " --quiet --json - " + args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }
  // Every frame's embedding, as `uvd embed` makes it.
  Embeddings embeddings() const {
    EXPECT_EQ(
        uvd("embed --video " + path("scene.mp4") + " --quiet --out " + path("e.npy")).exit_code, 0);
    return std::get<Embeddings>(io::read_embeddings_npy(path("e.npy")));
  }

  fs::path dir_;
};

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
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

TEST_F(DecomposeOutputsTest, StartEndAndFrameSkipDecomposeOnlyThoseFrames) {
  const Embeddings all = embeddings();
  ASSERT_EQ(all.rows(), 3 * kStage);
  // Frames at 0.5 s <= t < 3.9 s are 15 .. 116; every second one of those: 15, 17, ..., 115.
  Embeddings kept(51, all.cols());
  std::vector<int> frames;
  for (int r = 0; r < 51; ++r) {
    kept.row(r) = all.row(15 + 2 * r);
    frames.push_back(15 + 2 * r);
  }
  DecomposeParams params;
  params.min_interval = 4;
  params.gamma = 0.3;
  const std::vector<int> expected = decompose(kept, params);
  ASSERT_GE(expected.size(), 2u);
  std::vector<int> expected_frames;
  for (const int g : expected) expected_frames.push_back(frames[g]);

  for (const std::string range : {"--start 0.5 --end 3.9", "--start 00:00:00.500 --end 3.9s"}) {
    const auto json = decompose_json(range + " --frame-skip 1 --min-interval 4 --gamma 0.3");
    EXPECT_EQ(json.value("num_frames", 0), 51) << range;
    EXPECT_EQ(json.value("subgoals", std::vector<int>{}), expected) << range;
    EXPECT_EQ(json.value("subgoal_frames", std::vector<int>{}), expected_frames) << range;
    EXPECT_EQ(json["selection"].value("first_frame", -1), 15);
  }
  // The segment CSV counts frames of the video, and gives timecodes from its frame rate.
  const Result r =
      uvd("decompose --video " + path("scene.mp4") +
          " --quiet --start 0.5 --end 3.9 --frame-skip 1 --min-interval 4 --gamma 0.3 --csv -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), expected.size() + 1);
  EXPECT_EQ(rows[1][1], "15");
  EXPECT_EQ(rows[1][2], std::to_string(expected_frames[0]));
  EXPECT_EQ(rows[1][6], "00:00:00.500");
  EXPECT_EQ(rows[2][1], std::to_string(expected_frames[0] + 1));  // skipped frames included
  EXPECT_EQ(rows.back()[7], "00:00:03.833");                      // frame 115 / 30

  auto expect_rejected = [&](const std::string& args, const std::string& fragment) {
    const Result bad = uvd("decompose --video " + path("scene.mp4") + " --quiet " + args);
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_NE(bad.err.find(fragment), std::string::npos) << args << " -> " << bad.err;
  };
  expect_rejected("--start soon", "--start: 'soon' is not a time");
  expect_rejected("--start 2 --end 1", "--end: 1 is not after --start 2");
  expect_rejected("--start 00:61:00", "--start");
}

TEST_F(DecomposeOutputsTest, StatsCsvGivesEveryFramesDistancesSegmentAndSubgoal) {
  const Embeddings e = embeddings();
  const std::vector<int> subgoals = decompose(e, DecomposeParams{});
  ASSERT_GE(subgoals.size(), 2u);
  const Result r = uvd("decompose --video " + path("scene.mp4") + " --quiet --stats-csv -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(e.rows()) + 1);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"frame", "source_frame", "time_s", "timecode", "segment",
                                      "subgoal", "distance", "smoothed_distance", "is_subgoal"}));
  const std::vector<int> labels = relabel(subgoals, int(e.rows()));
  std::vector<double> smoothed(e.rows());
  int num_subgoal_rows = 0;
  for (int t = 0; t < e.rows(); ++t) {
    const auto& row = rows[t + 1];
    ASSERT_EQ(row.size(), 9u) << t;
    const int k = labels[t];
    EXPECT_EQ(row[4], std::to_string(k)) << t;
    EXPECT_EQ(row[5], std::to_string(subgoals[k])) << t;
    EXPECT_NEAR(std::stod(row[6]), (e.row(t) - e.row(subgoals[k])).norm(), 1e-5) << t;
    ASSERT_FALSE(row[7].empty()) << t;  // no --window: every frame's curve is known
    smoothed[t] = std::stod(row[7]);
    EXPECT_EQ(row[8], t == subgoals[k] ? "1" : "0") << t;
    num_subgoal_rows += row[8] == "1";
  }
  EXPECT_EQ(num_subgoal_rows, int(subgoals.size()));
  // UVD's definition: subgoal k - 1 is a local maximum of the smoothed distance to subgoal k.
  for (std::size_t k = 1; k < subgoals.size(); ++k) {
    const int g = subgoals[k - 1];
    // g's own row measures to g; the curve to subgoal k at g is the next rows' neighbour.
    EXPECT_LT(smoothed[g + 2], smoothed[g + 1]) << "segment " << k;
  }
}

TEST_F(DecomposeOutputsTest, SplitVideoWritesOneClipPerSegmentAndSaveImagesItsFrames) {
  const auto json = decompose_json("--split-video " + path("clips") + " --save-images 3");
  const auto subgoals = json.value("subgoal_frames", std::vector<int>{});
  ASSERT_GE(subgoals.size(), 2u);
  const auto clips = json.value("clips", std::vector<std::string>{});
  ASSERT_EQ(clips.size(), subgoals.size());
  int start = 0;
  int total = 0;
  for (std::size_t k = 0; k < clips.size(); ++k) {
    EXPECT_EQ(fs::path(clips[k]).filename().string(),
              "scene-segment-00" + std::to_string(k) + ".mp4");
    cv::VideoCapture clip(clips[k], cv::CAP_FFMPEG);
    ASSERT_TRUE(clip.isOpened()) << clips[k];
    EXPECT_NEAR(clip.get(cv::CAP_PROP_FPS), kFps, 0.01);
    int frames = 0;
    for (cv::Mat f; clip.read(f) && !f.empty(); ++frames) EXPECT_EQ(f.size(), cv::Size(96, 72));
    EXPECT_EQ(frames, subgoals[k] - start + 1) << "segment " << k;
    total += frames;
    // First, middle, last.
    const std::vector<int> want = {start, start + (subgoals[k] - start + 1) / 2, subgoals[k]};
    for (int i = 0; i < 3; ++i) {
      const auto& image = json["images"][3 * k + i];
      EXPECT_EQ(image["segment"], int(k));
      EXPECT_EQ(image["frame"], want[i]) << "segment " << k << " image " << i;
      EXPECT_FALSE(cv::imread(image["path"].get<std::string>()).empty());
    }
    start = subgoals[k] + 1;
  }
  EXPECT_EQ(total, 3 * kStage);
  EXPECT_EQ(json["images"].size(), 3 * clips.size());

  // Clips need frames; images need a folder.
  ASSERT_EQ(uvd("embed --video " + path("scene.mp4") + " --quiet --out " + path("e.npy")).exit_code,
            0);
  Result r = uvd("decompose --embeddings " + path("e.npy") + " --split-video " + path("c2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--split-video: needs frames"), std::string::npos) << r.err;
  r = uvd("decompose --video " + path("scene.mp4") + " --quiet --save-images 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--images-dir"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace uvd
