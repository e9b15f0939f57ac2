/// @file The wire decoder: real PNG/JPEG bytes written by OpenCV, raw buffers, hostile inputs.

#include "proto_lcm/image_decode.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "tests/fixtures/test_media.h"

namespace uvd::proto {
namespace {

std::vector<std::uint8_t> encode_file(const cv::Mat& rgb, const std::string& ext) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, bgr, bytes));
  return bytes;
}

std::string error_of(PixelFormat format, int w, int h, int stride,
                     const std::vector<std::uint8_t>& bytes, const DecodeLimits& limits = {}) {
  try {
    decode_image(format, w, h, stride, bytes.data(), bytes.size(), limits);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "";
}

TEST(Decode, PngIsLosslessAndRgbOrdered) {
  cv::Mat rgb = encode::testing::textured_image(64, 48, 3);
  rgb.at<cv::Vec3b>(0, 0) = {255, 0, 0};  // pure red in RGB
  const auto bytes = encode_file(rgb, ".png");
  const cv::Mat out = decode_image(PixelFormat::kPng, 0, 0, 0, bytes.data(), bytes.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(out, rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
  // Declared size that matches is accepted, by name too.
  const cv::Mat same = decode_image("png", 64, 48, 0, bytes.data(), bytes.size());
  EXPECT_EQ(same.size(), cv::Size(64, 48));
}

TEST(Decode, JpegIsCloseToTheOriginal) {
  const cv::Mat rgb = encode::testing::scene_frame(10, 20, 160, 120);
  const auto bytes = encode_file(rgb, ".jpg");
  const cv::Mat out = decode_image(PixelFormat::kJpeg, 160, 120, 0, bytes.data(), bytes.size());
  ASSERT_EQ(out.size(), rgb.size());
  cv::Mat diff;
  cv::absdiff(out, rgb, diff);
  EXPECT_LT(cv::mean(diff)[0], 4.0);
  EXPECT_GT(out.at<cv::Vec3b>(60, 60)[0] + 0, 0);
}

// The strict libjpeg decoder gives exactly the pixels OpenCV's imdecode gives for a good file.
TEST(Decode, JpegPixelsAreThoseOfImdecode) {
  const auto bytes = encode_file(encode::testing::scene_frame(10, 20, 160, 120), ".jpg");
  const cv::Mat out = decode_image(PixelFormat::kJpeg, 0, 0, 0, bytes.data(), bytes.size());
  cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  EXPECT_EQ(cv::norm(out, rgb, cv::NORM_INF), 0.0);
}

bool imdecode_accepts(const std::vector<std::uint8_t>& bytes) {
  return !cv::imdecode(bytes, cv::IMREAD_COLOR).empty();
}

// libjpeg only warns about corrupt or missing entropy-coded data and returns garbage or grey
// rows, which imdecode passes as a picture; here each is a DecodeError naming the reason.
TEST(Decode, JpegWithCorruptOrMissingScanDataIsAnError) {
  const auto good = encode_file(encode::testing::textured_image(96, 64, 5), ".jpg");
  const std::size_t body = encode::testing::jpeg_scan_start(good);
  std::mt19937 rng(11);
  int imdecode_accepted = 0;
  for (int trial = 0; trial < 20; ++trial) {
    auto bytes = good;  // random body bytes (no 0xFF, so no marker), the end marker kept
    for (std::size_t i = body; i + 2 < bytes.size(); ++i)
      bytes[i] = static_cast<std::uint8_t>(rng() % 255);
    imdecode_accepted += imdecode_accepts(bytes);
    const std::string error = error_of(PixelFormat::kJpeg, 0, 0, 0, bytes);
    EXPECT_NE(error.find("jpeg: corrupt ("), std::string::npos)
        << "trial " << trial << ": " << error;
  }
  EXPECT_GT(imdecode_accepted, 0) << "no case imdecode would have let through";

  // Truncated in the scan, with an end-of-image marker appended.
  auto truncated =
      std::vector<std::uint8_t>(good.begin(), good.begin() + body + (good.size() - body) / 2);
  truncated.insert(truncated.end(), {0xFF, 0xD9});
  EXPECT_TRUE(imdecode_accepts(truncated));
  const std::string error = error_of(PixelFormat::kJpeg, 0, 0, 0, truncated);
  EXPECT_NE(error.find("jpeg: corrupt ("), std::string::npos) << error;
}

TEST(Decode, DeclaredSizeMismatchIsAnError) {
  const auto bytes = encode_file(encode::testing::textured_image(32, 16, 1), ".png");
  EXPECT_NE(error_of(PixelFormat::kPng, 16, 32, 0, bytes).find("does not match"),
            std::string::npos);
}

TEST(Decode, EmptyCorruptAndTruncatedInputsAreNamedErrors) {
  EXPECT_NE(error_of(PixelFormat::kJpeg, 0, 0, 0, {}).find("empty"), std::string::npos);
  const std::vector<std::uint8_t> garbage(500, 0x5a);
  EXPECT_NE(error_of(PixelFormat::kPng, 0, 0, 0, garbage).find("signature"), std::string::npos);
  EXPECT_NE(error_of(PixelFormat::kJpeg, 0, 0, 0, garbage).find("signature"), std::string::npos);

  const auto jpeg = encode_file(encode::testing::textured_image(200, 150, 2), ".jpg");
  const std::vector<std::uint8_t> half_jpeg(jpeg.begin(), jpeg.begin() + jpeg.size() / 2);
  EXPECT_NE(error_of(PixelFormat::kJpeg, 0, 0, 0, half_jpeg).find("truncated"), std::string::npos);
  const std::vector<std::uint8_t> header_only(jpeg.begin(), jpeg.begin() + 40);
  EXPECT_NE(error_of(PixelFormat::kJpeg, 0, 0, 0, header_only).find("truncated"),
            std::string::npos);

  const auto png = encode_file(encode::testing::textured_image(200, 150, 2), ".png");
  const std::vector<std::uint8_t> half_png(png.begin(), png.begin() + png.size() / 2);
  EXPECT_NE(error_of(PixelFormat::kPng, 0, 0, 0, half_png), "");
  const std::vector<std::uint8_t> tiny_png(png.begin(), png.begin() + 20);
  EXPECT_NE(error_of(PixelFormat::kPng, 0, 0, 0, tiny_png).find("truncated"), std::string::npos);
}

TEST(Decode, HugeDeclaredOrHeaderSizesAreRefusedBeforeDecoding) {
  // A real PNG whose IHDR claims 60000 x 60000: refused from the header alone.
  auto png = encode_file(encode::testing::textured_image(8, 8, 4), ".png");
  const std::uint8_t big[4] = {0x00, 0x00, 0xEA, 0x60};  // 60000
  std::copy(big, big + 4, png.begin() + 16);
  std::copy(big, big + 4, png.begin() + 20);
  EXPECT_NE(error_of(PixelFormat::kPng, 0, 0, 0, png).find("exceeds the cap"), std::string::npos);
  // The largest 32-bit sizes: their product overflows 64 bits (found by fuzz_image_decode).
  const std::uint8_t huge[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  std::copy(huge, huge + 4, png.begin() + 16);
  std::copy(huge, huge + 4, png.begin() + 20);
  EXPECT_NE(error_of(PixelFormat::kPng, 0, 0, 0, png)
                .find("4294967295x4294967295 = "
                      "18446744065119617024 pixels exceeds"),
            std::string::npos)
      << error_of(PixelFormat::kPng, 0, 0, 0, png);
  // A JPEG over a small configured cap.
  const auto jpeg = encode_file(encode::testing::textured_image(100, 100, 4), ".jpg");
  DecodeLimits small;
  small.max_pixels = 5000;
  EXPECT_NE(error_of(PixelFormat::kJpeg, 0, 0, 0, jpeg, small).find("exceeds the cap"),
            std::string::npos);
  // Raw: declared 100000 x 100000.
  const std::vector<std::uint8_t> raw(3000, 0);
  EXPECT_NE(error_of(PixelFormat::kRgb8, 100000, 100000, 0, raw).find("exceeds the cap"),
            std::string::npos);
  DecodeLimits bytes_cap;
  bytes_cap.max_bytes = 100;
  EXPECT_NE(error_of(PixelFormat::kRgb8, 10, 10, 0, raw, bytes_cap).find("bytes exceeds"),
            std::string::npos);
}

TEST(Decode, RawBuffersWithStride) {
  const int w = 5, h = 3, stride = 20;  // 15 bytes of pixels + 5 of padding per row
  std::vector<std::uint8_t> buf(stride * (h - 1) + w * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        buf[y * stride + x * 3 + c] = static_cast<std::uint8_t>(10 * y + x + 100 * c);
  const cv::Mat rgb = decode_image(PixelFormat::kRgb8, w, h, stride, buf.data(), buf.size());
  EXPECT_EQ(rgb.at<cv::Vec3b>(2, 4), cv::Vec3b(24, 124, 224));
  const cv::Mat from_bgr = decode_image(PixelFormat::kBgr8, w, h, stride, buf.data(), buf.size());
  EXPECT_EQ(from_bgr.at<cv::Vec3b>(2, 4), cv::Vec3b(224, 124, 24));
  EXPECT_TRUE(from_bgr.isContinuous());

  const std::vector<std::uint8_t> grey = {0, 50, 100, 150, 200, 250};
  const cv::Mat mono = decode_image(PixelFormat::kMono8, 3, 2, 0, grey.data(), grey.size());
  EXPECT_EQ(mono.type(), CV_8UC3);
  EXPECT_EQ(mono.at<cv::Vec3b>(1, 2), cv::Vec3b(250, 250, 250));
}

TEST(Decode, RawSizeErrorsNameTheReason) {
  const std::vector<std::uint8_t> buf(40, 0);
  EXPECT_NE(error_of(PixelFormat::kRgb8, 5, 3, 0, buf).find("needs 45"), std::string::npos);
  EXPECT_NE(error_of(PixelFormat::kRgb8, 5, 2, 10, buf).find("stride 10 is smaller"),
            std::string::npos);
  EXPECT_NE(error_of(PixelFormat::kMono8, 0, 3, 0, buf).find("must be positive"),
            std::string::npos);
  EXPECT_NE(error_of(PixelFormat::kMono8, -1, 3, 0, buf).find("negative"), std::string::npos);
}

TEST(Decode, UnknownFormatName) {
  const std::vector<std::uint8_t> buf(3, 0);
  try {
    decode_image("yuv420", 1, 1, 0, buf.data(), buf.size());
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown pixel format 'yuv420'"), std::string::npos);
  }
}

// Randomly damaged real files either decode or throw DecodeError: no crash, no hang.
TEST(Decode, MutatedFilesNeverCrash) {
  std::mt19937 rng(7);
  for (const char* ext : {".jpg", ".png"}) {
    const auto original = encode_file(encode::testing::textured_image(96, 64, 9), ext);
    const PixelFormat format = ext[1] == 'j' ? PixelFormat::kJpeg : PixelFormat::kPng;
    int errors = 0;
    for (int trial = 0; trial < 150; ++trial) {
      auto bytes = original;
      const int flips = 1 + trial % 8;
      for (int k = 0; k < flips; ++k)
        bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
      if (trial % 5 == 0) bytes.resize(rng() % bytes.size() + 1);
      try {
        // A damaged header may declare another size; the result must still be a whole image.
        const cv::Mat out = decode_image(format, 0, 0, 0, bytes.data(), bytes.size());
        EXPECT_EQ(out.type(), CV_8UC3);
        EXPECT_FALSE(out.empty());
      } catch (const DecodeError&) {
        ++errors;
      }
    }
    EXPECT_GT(errors, 0) << ext;
  }
}

}  // namespace
}  // namespace uvd::proto
