/// @file Video files and frame folders written by OpenCV, read back through the frame sources
/// and the encode pipeline.

#include "daemon/encode/frame_source.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "daemon/encode/pipeline.h"
#include "daemon/encode/pixel_encoder.h"
#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_frames" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const proto::DecodeError& e) {
    return e.what();
  }
  return "";
}

TEST(NaturalSort, DigitRunsCompareByValue) {
  std::vector<std::string> names = {"f10.png", "f2.png",  "f1.png",  "f02.png",
                                    "g1.png",  "f1a.png", "f100.png"};
  std::sort(names.begin(), names.end(), natural_less);
  EXPECT_EQ(names, (std::vector<std::string>{"f1.png", "f1a.png", "f02.png", "f2.png", "f10.png",
                                             "f100.png", "g1.png"}));
  EXPECT_FALSE(natural_less("a", "a"));
}

TEST(FramesDir, ReadsImagesInNaturalOrder) {
  const fs::path dir = temp("natural");
  for (int i : {10, 2, 1, 33}) {
    cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(0, 0, i * 7));  // red channel encodes i
    cv::imwrite((dir / ("frame_" + std::to_string(i) + (i % 2 ? ".png" : ".PNG"))).string(), bgr);
  }
  std::ofstream(dir / "notes.txt") << "ignored";
  auto source = open_frames_dir(dir.string(), 10.0);
  EXPECT_EQ(source->frame_count(), 4);
  std::vector<int> order;
  while (auto frame = source->next()) {
    order.push_back(frame->rgb.at<cv::Vec3b>(0, 0)[0] / 7);
    ASSERT_TRUE(frame->time_s.has_value());
    EXPECT_DOUBLE_EQ(*frame->time_s, frame->index / 10.0);
  }
  EXPECT_EQ(order, (std::vector<int>{1, 2, 10, 33}));
}

TEST(FramesDir, ErrorsNameTheProblem) {
  EXPECT_NE(error_of([] { open_frames_dir("/nonexistent/dir"); }).find("not a directory"),
            std::string::npos);
  const fs::path empty = temp("empty");
  EXPECT_NE(error_of([&] { open_frames_dir(empty.string()); }).find("no .png/.jpg/.jpeg"),
            std::string::npos);
  const fs::path bad = temp("bad");
  std::ofstream(bad / "0.png") << "not a png";
  auto source = open_frames_dir(bad.string());
  EXPECT_NE(error_of([&] { source->next(); }).find("0.png"), std::string::npos);
  EXPECT_NE(error_of([&] { open_frames_dir(bad.string(), -1.0); }).find("fps"), std::string::npos);
}

// An H.264 video with B-frames (made by the ffmpeg program): OpenCV reports position 0 for the
// frames FFmpeg flushes at the end; their times come from the index and the frame rate.
TEST(Video, FramesFlushedAtTheEndKeepIncreasingTimes) {
  const fs::path path = temp("bframes") / "bframes.mp4";
  ASSERT_EQ(std::system(("ffmpeg -y -loglevel error -f lavfi -i testsrc=size=160x120:rate=25 -t 2 "
                         "-c:v libx264 -bf 3 -pix_fmt yuv420p " +
                         path.string())
                            .c_str()),
            0);
  auto source = open_video(path.string());
  std::vector<double> times;
  while (auto frame = source->next()) {
    ASSERT_TRUE(frame->time_s.has_value()) << frame->index;
    times.push_back(*frame->time_s);
  }
  ASSERT_EQ(times.size(), 50u);
  for (std::size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(times[i], static_cast<double>(i) / 25.0, 1e-6) << "frame " << i;
}

TEST(Video, ReadsBackWhatWasWritten) {
  for (const char* ext : {".avi", ".mp4"}) {
    const fs::path path = temp("video") / (std::string("scene") + ext);
    ASSERT_TRUE(testing::write_scene_video(path.string(), 10, 160, 120, 25.0)) << ext;
    auto source = open_video(path.string());
    EXPECT_NEAR(source->fps().value_or(0), 25.0, 1e-6);
    int n = 0;
    while (auto frame = source->next()) {
      EXPECT_EQ(frame->rgb.size(), cv::Size(160, 120));
      EXPECT_EQ(frame->index, n);
      ASSERT_TRUE(frame->time_s.has_value());
      EXPECT_NEAR(*frame->time_s, n / 25.0, 0.021);
      // Colour order: the sliding block is red (RGB), in the first frame at x = 10..30.
      if (n == 0) {
        const cv::Vec3b block = frame->rgb.at<cv::Vec3b>(67, 20);
        EXPECT_GT(block[0], 150) << ext;
        EXPECT_LT(block[2], 90) << ext;
      }
      ++n;
    }
    EXPECT_EQ(n, 30) << ext;
  }
}

TEST(Video, MissingCorruptAndHugeVideosAreErrors) {
  EXPECT_NE(error_of([] { open_video("/nonexistent.mp4"); }).find("file not found"),
            std::string::npos);
  const fs::path dir = temp("corrupt");
  std::ofstream(dir / "noise.mp4") << std::string(10000, 'x');
  EXPECT_NE(error_of([&] { open_video((dir / "noise.mp4").string()); }).find("FFmpeg"),
            std::string::npos);
  // A real video cut in half: reading stops cleanly (frames before the cut or none).
  const fs::path full = dir / "full.avi";
  ASSERT_TRUE(testing::write_scene_video(full.string(), 10, 160, 120, 25.0));
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "half.avi", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    auto source = open_video((dir / "half.avi").string());
    int n = 0;
    while (source->next()) ++n;
    EXPECT_LT(n, 30);
  } catch (const proto::DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("half.avi"), std::string::npos);
  }
  proto::DecodeLimits small;
  small.max_pixels = 1000;
  EXPECT_NE(error_of([&] { open_video(full.string(), small); }).find("exceed the cap"),
            std::string::npos);
}

TEST(Pipeline, MatchesDirectEncodingAndKeepsTimesAndThumbnails) {
  const fs::path path = temp("pipeline") / "scene.avi";
  ASSERT_TRUE(testing::write_scene_video(path.string(), 15, 320, 240, 30.0));
  PixelEncoder encoder(4);  // several batches, the last one partial
  auto source = open_video(path.string());
  int calls = 0;
  PipelineOptions options;
  options.thumbnail_side = 64;
  options.progress = [&](int done, std::optional<int> total) {
    ++calls;
    EXPECT_LE(done, 45);
    EXPECT_EQ(total.value_or(45), 45);
  };
  const EncodedFrames encoded = encode_source(*source, encoder, options);
  ASSERT_EQ(encoded.embeddings.rows(), 45);
  EXPECT_EQ(calls, 12);
  ASSERT_EQ(encoded.thumbnails.size(), 45u);
  EXPECT_EQ(encoded.thumbnails[0].size(), cv::Size(64, 48));
  ASSERT_EQ(encoded.times.size(), 45u);
  EXPECT_NEAR(encoded.times[30].value_or(-1), 1.0, 0.034);
  EXPECT_GT(encoded.encode_ms, 0);
  EXPECT_GT(encoded.load_ms, 0);

  auto again = open_video(path.string());
  std::vector<cv::Mat> frames;
  while (auto f = again->next()) frames.push_back(f->rgb);
  EXPECT_EQ((encoder.encode(frames) - encoded.embeddings).cwiseAbs().maxCoeff(), 0.0f);
}

TEST(Pipeline, ReaderErrorsReachTheCaller) {
  const fs::path dir = temp("pipeline_bad");
  cv::imwrite((dir / "1.png").string(), cv::Mat(20, 20, CV_8UC3, cv::Scalar::all(9)));
  std::ofstream(dir / "2.png") << "broken";
  cv::imwrite((dir / "3.png").string(), cv::Mat(20, 20, CV_8UC3, cv::Scalar::all(9)));
  PixelEncoder encoder(1);
  auto source = open_frames_dir(dir.string());
  EXPECT_NE(error_of([&] { encode_source(*source, encoder); }).find("2.png"), std::string::npos);
}

}  // namespace
}  // namespace uvd::encode
