/// @file The wire-image codec: every encoding in and out of image_data_t, bot_core.image_t
/// conversion, thumbnails, and errors that name the field.

#include "proto_lcm/image_codec.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace uvd::proto {
namespace {

// A small RGB image with distinct channels, so a swapped channel order shows.
cv::Mat gradient(int width, int height) {
  cv::Mat rgb(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      rgb.at<cv::Vec3b>(y, x) = {static_cast<std::uint8_t>(10 * x),
                                 static_cast<std::uint8_t>(20 * y),
                                 static_cast<std::uint8_t>(200 - x - y)};
  return rgb;
}

template <typename Call>
std::string error_of(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ImageCodec, LosslessEncodingsRoundTripExactly) {
  const cv::Mat rgb = gradient(7, 5);
  for (const std::int8_t encoding :
       {uvd::image_data_t::ENCODING_PNG, uvd::image_data_t::ENCODING_RGB8,
        uvd::image_data_t::ENCODING_BGR8}) {
    const uvd::image_data_t wire = encode(rgb, encoding);
    EXPECT_EQ(wire.encoding, encoding);
    EXPECT_EQ(wire.width, 7);
    EXPECT_EQ(wire.height, 5);
    EXPECT_EQ(wire.size, static_cast<int>(wire.data.size()));
    EXPECT_EQ(cv::norm(decode(wire), rgb, cv::NORM_INF), 0.0) << int{encoding};
  }
  // Raw rgb8 is the pixels in R, G, B order; bgr8 swaps them.
  const uvd::image_data_t raw = encode(rgb, uvd::image_data_t::ENCODING_RGB8);
  EXPECT_EQ(raw.data[0], 0);
  EXPECT_EQ(raw.data[2], 200);
  EXPECT_EQ(encode(rgb, uvd::image_data_t::ENCODING_BGR8).data[0], 200);
}

TEST(ImageCodec, JpegAndMonoAreClose) {
  cv::Mat rgb(32, 48, CV_8UC3, cv::Scalar(90, 140, 40));
  const cv::Mat jpeg = decode(encode(rgb, uvd::image_data_t::ENCODING_JPEG));
  EXPECT_LT(cv::norm(jpeg, rgb, cv::NORM_INF), 8.0);
  const cv::Mat mono = decode(encode(rgb, uvd::image_data_t::ENCODING_MONO8));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  EXPECT_EQ(mono.at<cv::Vec3b>(3, 4), cv::Vec3b::all(grey.at<std::uint8_t>(3, 4)));
}

TEST(ImageCodec, BadWireImagesNameTheField) {
  uvd::image_data_t wire = encode(gradient(4, 4), uvd::image_data_t::ENCODING_RGB8);
  wire.size += 1;
  EXPECT_NE(error_of([&] { decode(wire); }).find("image.size"), std::string::npos);
  wire.size -= 1;
  wire.encoding = 9;
  EXPECT_NE(error_of([&] { decode(wire); }).find("image.encoding: unknown value 9"),
            std::string::npos);
  EXPECT_NE(error_of([] { encode(cv::Mat(2, 2, CV_8UC1), uvd::image_data_t::ENCODING_PNG); }), "");
  EXPECT_NE(error_of([] { encode(gradient(2, 2), 0); }).find("image.encoding"), std::string::npos);
}

TEST(ImageCodec, EncodingNames) {
  EXPECT_EQ(encoding_from_name("jpeg"), uvd::image_data_t::ENCODING_JPEG);
  EXPECT_EQ(encoding_from_name("jpg"), uvd::image_data_t::ENCODING_JPEG);
  EXPECT_EQ(encoding_from_name("png"), uvd::image_data_t::ENCODING_PNG);
  EXPECT_EQ(encoding_from_name("raw"), uvd::image_data_t::ENCODING_RGB8);
  EXPECT_EQ(encoding_from_name("rgb8"), uvd::image_data_t::ENCODING_RGB8);
  EXPECT_EQ(encoding_from_name("bgr8"), uvd::image_data_t::ENCODING_BGR8);
  EXPECT_EQ(encoding_from_name("mono8"), uvd::image_data_t::ENCODING_MONO8);
  EXPECT_NE(error_of([] { encoding_from_name("webp"); }).find("'webp'"), std::string::npos);
}

TEST(ImageCodec, ThumbnailsShrinkToTheLongerSideAndNeverGrow) {
  const uvd::image_data_t small = thumbnail(cv::Mat(60, 120, CV_8UC3, cv::Scalar::all(7)), 30);
  EXPECT_EQ(small.encoding, uvd::image_data_t::ENCODING_JPEG);
  EXPECT_EQ(decode(small).size(), cv::Size(30, 15));
  EXPECT_EQ(decode(thumbnail(cv::Mat(10, 20, CV_8UC3, cv::Scalar::all(7)), 30)).size(),
            cv::Size(20, 10));
}

TEST(ImageCodec, BotCoreImagesBecomeImageData) {
  const cv::Mat rgb = gradient(3, 2);
  bot_core::image_t image{};
  image.width = 3;
  image.height = 2;
  image.row_stride = 12;  // 9 bytes of pixels and 3 of padding per row
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
  image.data.assign(24, 0);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 3; ++c) image.data[y * 12 + x * 3 + c] = rgb.at<cv::Vec3b>(y, x)[c];
  image.size = 24;
  const uvd::image_data_t wire = from_bot_core(image);
  EXPECT_EQ(wire.encoding, uvd::image_data_t::ENCODING_RGB8);
  EXPECT_EQ(wire.row_stride, 12);
  EXPECT_EQ(cv::norm(decode(wire), rgb, cv::NORM_INF), 0.0);

  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_BGR;
  EXPECT_EQ(from_bot_core(image).encoding, uvd::image_data_t::ENCODING_BGR8);
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_GRAY;
  EXPECT_EQ(from_bot_core(image).encoding, uvd::image_data_t::ENCODING_MONO8);
  bot_core::image_t mjpeg = image;
  mjpeg.pixelformat = bot_core::image_t::PIXEL_FORMAT_MJPEG;
  mjpeg.data = encode(rgb, uvd::image_data_t::ENCODING_JPEG).data;
  mjpeg.size = static_cast<int>(mjpeg.data.size());
  EXPECT_EQ(from_bot_core(mjpeg).row_stride, 0);
  EXPECT_EQ(decode(from_bot_core(mjpeg)).size(), rgb.size());

  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_YUYV;
  EXPECT_NE(error_of([&] { from_bot_core(image); }).find("pixelformat: 1448695129"),
            std::string::npos);
  image.pixelformat = bot_core::image_t::PIXEL_FORMAT_RGB;
  image.size = 23;
  EXPECT_NE(error_of([&] { from_bot_core(image); }).find("size: differs"), std::string::npos);
}

}  // namespace
}  // namespace uvd::proto
