/// @file Test media generation.

#include "tests/encode/test_media.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace uvd::encode::testing {
namespace {

cv::Mat to_rgb(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace

cv::Mat textured_image(int width, int height, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat img(height, width, CV_32FC3);
  // Illumination gradient and low-frequency colour blobs.
  cv::Mat noise_small(8, 8, CV_32FC3);
  rng.fill(noise_small, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::resize(noise_small, img, img.size(), 0, 0, cv::INTER_CUBIC);
  // Checkerboards and stripes of several frequencies (aliasing bait).
  for (int k = 0; k < 6; ++k) {
    const int x0 = rng.uniform(0, width * 3 / 4);
    const int y0 = rng.uniform(0, height * 3 / 4);
    const int w = rng.uniform(width / 8, width / 3);
    const int h = rng.uniform(height / 8, height / 3);
    const int period = rng.uniform(2, 12);
    const cv::Vec3f a(rng.uniform(0.f, 255.f), rng.uniform(0.f, 255.f), rng.uniform(0.f, 255.f));
    for (int y = y0; y < std::min(height, y0 + h); ++y)
      for (int x = x0; x < std::min(width, x0 + w); ++x)
        if ((((x / period) + (k % 2 ? y / period : 0)) % 2) == 0) img.at<cv::Vec3f>(y, x) = a;
  }
  // Solid shapes with hard edges, thin lines and text.
  for (int k = 0; k < 10; ++k) {
    const cv::Scalar colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
    const cv::Point c(rng.uniform(0, width), rng.uniform(0, height));
    if (k % 3 == 0) {
      cv::circle(img, c, rng.uniform(3, std::max(4, width / 6)), colour, cv::FILLED, cv::LINE_AA);
    } else if (k % 3 == 1) {
      cv::line(img, c, {rng.uniform(0, width), rng.uniform(0, height)}, colour, 1, cv::LINE_AA);
    } else {
      cv::putText(img, "uvd 42", c, cv::FONT_HERSHEY_SIMPLEX, 0.4 + 0.2 * (k % 4), colour, 1,
                  cv::LINE_AA);
    }
  }
  // Sensor noise.
  cv::Mat noise(img.size(), CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
  img += noise;
  cv::Mat out;
  img.convertTo(out, CV_8UC3);  // saturating
  return out;
}

cv::Mat scene_frame(int t, int frames_per_stage, int width, int height) {
  const double sx = width / 320.0;
  const double sy = height / 240.0;
  const auto P = [&](double x, double y) {
    return cv::Point(static_cast<int>(x * sx), static_cast<int>(y * sy));
  };
  cv::Mat bgr(height, width, CV_8UC3);
  // Wall with a soft vertical gradient, a table, a cabinet.
  for (int y = 0; y < height; ++y)
    bgr.row(y).setTo(cv::Scalar(200 - 60.0 * y / height, 190 - 40.0 * y / height, 170));
  cv::rectangle(bgr, P(0, 150), P(320, 240), cv::Scalar(60, 90, 130), cv::FILLED);
  cv::rectangle(bgr, P(200, 60), P(300, 150), cv::Scalar(90, 110, 120), cv::FILLED);
  // Each stage: the gripper travels to its object (first 40 %), moves it (next 50 %), rests.
  const auto phase = [&](int k, double from, double to) {
    const double u = (t - k * frames_per_stage) / static_cast<double>(frames_per_stage);
    const double v = std::clamp((u - from) / (to - from), 0.0, 1.0);
    return v * v * (3 - 2 * v);  // smoothstep: objects accelerate and brake
  };
  const auto travel = [&](int k) { return phase(k, 0.0, 0.4); };
  const auto move = [&](int k) { return phase(k, 0.4, 0.9); };
  const auto lerp = [](cv::Point2d a, cv::Point2d b, double u) { return a + (b - a) * u; };
  // Stage 0: the block slides right on the table.
  const double bx = 20 + 120 * move(0);
  cv::rectangle(bgr, P(bx, 120), P(bx + 40, 150), cv::Scalar(40, 40, 200), cv::FILLED, cv::LINE_AA);
  // Stage 1: the drawer opens (moves down).
  const double open = 35 * move(1);
  cv::rectangle(bgr, P(210, 100 + open), P(290, 140 + open), cv::Scalar(40, 160, 200), cv::FILLED,
                cv::LINE_AA);
  cv::rectangle(bgr, P(240, 115 + open), P(260, 122 + open), cv::Scalar(30, 30, 30), cv::FILLED);
  // Stage 2: the ball is lifted.
  const double by = 200 - 140 * move(2);
  cv::circle(bgr, P(60, by), static_cast<int>(14 * sx), cv::Scalar(60, 180, 60), cv::FILLED,
             cv::LINE_AA);
  // The gripper: home -> block -> drawer handle -> ball, carrying each object as it moves.
  const cv::Point2d home(160, 40), block(bx + 20, 112), handle(250, 108 + open), ball(60, by - 16);
  cv::Point2d g = home;
  if (t < frames_per_stage) {
    g = lerp(home, {40, 112}, travel(0));
    if (move(0) > 0) g = block;
  } else if (t < 2 * frames_per_stage) {
    g = lerp({160, 112}, {250, 108}, travel(1));
    if (move(1) > 0) g = handle;
  } else {
    g = lerp({250, 143}, {60, 184}, travel(2));
    if (move(2) > 0) g = ball;
  }
  cv::line(bgr, P(g.x, 0), P(g.x, g.y - 8), cv::Scalar(70, 70, 70), static_cast<int>(6 * sx),
           cv::LINE_AA);
  cv::rectangle(bgr, P(g.x - 14, g.y - 10), P(g.x + 14, g.y - 4), cv::Scalar(50, 50, 50),
                cv::FILLED, cv::LINE_AA);
  cv::rectangle(bgr, P(g.x - 14, g.y - 10), P(g.x - 10, g.y + 4), cv::Scalar(50, 50, 50),
                cv::FILLED, cv::LINE_AA);
  cv::rectangle(bgr, P(g.x + 10, g.y - 10), P(g.x + 14, g.y + 4), cv::Scalar(50, 50, 50),
                cv::FILLED, cv::LINE_AA);
  return to_rgb(bgr);
}

bool write_scene_video(const std::string& path, int frames_per_stage, int width, int height,
                       double fps) {
  const std::string ext = std::filesystem::path(path).extension().string();
  const int fourcc = ext == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                   : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  cv::VideoWriter writer(path, cv::CAP_FFMPEG, fourcc, fps, {width, height});
  if (!writer.isOpened()) return false;
  for (int t = 0; t < 3 * frames_per_stage; ++t) {
    cv::Mat bgr;
    cv::cvtColor(scene_frame(t, frames_per_stage, width, height), bgr, cv::COLOR_RGB2BGR);
    writer.write(bgr);
  }
  return true;
}

std::vector<std::string> write_parity_images(const std::string& dir) {
  std::filesystem::create_directories(dir);
  struct Spec {
    int width, height;
    const char* ext;
  };
  const Spec specs[] = {{640, 480, "png"}, {480, 640, "png"},  {1280, 720, "jpg"},
                        {300, 200, "png"}, {224, 224, "png"},  {500, 375, "jpg"},
                        {97, 131, "png"},  {1024, 1024, "jpg"}};
  std::vector<std::string> paths;
  unsigned seed = 1;
  for (const Spec& s : specs) {
    cv::Mat bgr;
    cv::cvtColor(textured_image(s.width, s.height, seed), bgr, cv::COLOR_RGB2BGR);
    const std::string path = dir + "/image_" + std::to_string(seed) + "_" +
                             std::to_string(s.width) + "x" + std::to_string(s.height) + "." + s.ext;
    cv::imwrite(path, bgr, {cv::IMWRITE_JPEG_QUALITY, 92});
    paths.push_back(path);
    ++seed;
  }
  return paths;
}

std::size_t jpeg_scan_start(const std::vector<std::uint8_t>& jpeg) {
  for (std::size_t i = 2; i + 3 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xDA) return i + 2 + (jpeg[i + 2] << 8 | jpeg[i + 3]);
  }
  throw std::invalid_argument("jpeg_scan_start: no start of scan");
}

}  // namespace uvd::encode::testing
