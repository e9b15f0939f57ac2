/// @file Preprocessing presets and the torchvision-equivalent antialiased resize.

#include "daemon/encode/preset.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/encode/resize.h"
#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

cv::Mat to_float(const cv::Mat& rgb) {
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3);
  return f;
}

// Values of channel c of a 1 x 3 x S x S blob as an S x S matrix.
cv::Mat plane(const cv::Mat& blob, int c) {
  return cv::Mat(blob.size[2], blob.size[3], CV_32F, const_cast<float*>(blob.ptr<float>(0, c)));
}

TEST(Resize, ConstantImageStaysConstant) {
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kBicubic}) {
    const cv::Mat src(37, 53, CV_32FC3, cv::Scalar(12.5, 100, 250));
    for (const cv::Size out : {cv::Size(10, 7), cv::Size(53, 37), cv::Size(200, 90)}) {
      const cv::Mat dst = resize_antialiased(src, out.width, out.height, interpolation,
                                             {0, 0, out.width, out.height});
      ASSERT_EQ(dst.size(), out);
      cv::Mat diff;
      cv::absdiff(dst, cv::Scalar(12.5, 100, 250), diff);
      EXPECT_LT(cv::norm(diff, cv::NORM_INF), 1e-3);
    }
  }
}

TEST(Resize, SameSizeIsIdentity) {
  const cv::Mat src = to_float(testing::textured_image(64, 40, 2));
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kBicubic}) {
    const cv::Mat dst = resize_antialiased(src, 64, 40, interpolation, {0, 0, 64, 40});
    EXPECT_LT(cv::norm(dst, src, cv::NORM_INF), 1e-4);
  }
}

TEST(Resize, DownscalingAntialiases) {
  // A 1-pixel checkerboard has no low frequency content: antialiased downscaling gives its
  // mean everywhere, where plain bilinear sampling would alias to 0 or 255.
  cv::Mat src(64, 64, CV_32FC3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      src.at<cv::Vec3f>(y, x) = cv::Vec3f::all((x + y) % 2 ? 255.f : 0.f);
  const cv::Mat dst = resize_antialiased(src, 16, 16, Interpolation::kBilinear, {0, 0, 16, 16});
  cv::Mat diff;
  cv::absdiff(dst, cv::Scalar::all(127.5), diff);
  EXPECT_LT(cv::norm(diff, cv::NORM_INF), 1.0);
}

TEST(Resize, RoiEqualsCropOfTheFullResize) {
  const cv::Mat src = to_float(testing::textured_image(300, 200, 3));
  for (Interpolation interpolation : {Interpolation::kBilinear, Interpolation::kBicubic}) {
    const cv::Mat full = resize_antialiased(src, 384, 256, interpolation, {0, 0, 384, 256});
    const cv::Rect roi(80, 16, 224, 224);
    const cv::Mat part = resize_antialiased(src, 384, 256, interpolation, roi);
    EXPECT_EQ(cv::norm(part, full(roi), cv::NORM_INF), 0.0);
  }
}

TEST(Resize, BadArgumentsThrow) {
  const cv::Mat src(10, 10, CV_32FC3, cv::Scalar::all(1));
  EXPECT_THROW(resize_antialiased(src, 0, 5, Interpolation::kBilinear, {0, 0, 1, 1}),
               std::invalid_argument);
  EXPECT_THROW(resize_antialiased(src, 5, 5, Interpolation::kBilinear, {0, 0, 6, 5}),
               std::invalid_argument);
  EXPECT_THROW(
      resize_antialiased(cv::Mat(4, 4, CV_8UC3), 5, 5, Interpolation::kBilinear, {0, 0, 5, 5}),
      std::invalid_argument);
}

TEST(Preset, TableHasTheDocumentedPresets) {
  for (const char* name : {"vip", "r3m", "liv", "clip-rn50", "resnet50", "vip-squash"}) {
    const Preset& p = preset_by_name(name);
    EXPECT_EQ(p.input_size, 224) << name;
    EXPECT_NO_THROW(validate(p));
    EXPECT_FALSE(p.source.empty());
  }
  EXPECT_EQ(preset_by_name("clip-rn50").interpolation, Interpolation::kBicubic);
  EXPECT_FLOAT_EQ(preset_by_name("liv").mean[0], 0.48145466f);
  EXPECT_FLOAT_EQ(preset_by_name("vip").std[2], 0.225f);
  EXPECT_EQ(preset_by_name("vip-squash").resize, ResizeMode::kSquash);
  try {
    preset_by_name("dino");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: vip"), std::string::npos);
  }
}

TEST(Preset, JsonRoundTripAndOverrides) {
  for (const Preset& p : builtin_presets()) {
    const Preset back = preset_from_json(preset_to_json(p));
    EXPECT_EQ(preset_to_json(back), preset_to_json(p)) << p.name;
  }
  const Preset custom = preset_from_json(
      nlohmann::json{{"base", "vip"}, {"resize", "squash"}, {"input_size", 160}, {"bgr", true}});
  EXPECT_EQ(custom.resize, ResizeMode::kSquash);
  EXPECT_EQ(custom.input_size, 160);
  EXPECT_EQ(custom.resize_size, 160);
  EXPECT_TRUE(custom.bgr);
  EXPECT_FLOAT_EQ(custom.mean[1], 0.456f);
  EXPECT_EQ(preset_from_json("r3m").name, "r3m");

  const auto error = [](const nlohmann::json& j) {
    try {
      preset_from_json(j);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"base", "vip"}, {"colour", 1}}).find("preset.colour: unknown field"),
            std::string::npos);
  EXPECT_NE(error({{"resize", "stretch"}}).find("preset.resize"), std::string::npos);
  EXPECT_NE(error({{"std", {1, 0, 1}}}).find("preset.std"), std::string::npos);
  EXPECT_NE(error({{"mean", {1, 2}}}).find("preset.mean"), std::string::npos);
  EXPECT_NE(error({{"input_size", "big"}}).find("preset.input_size: wrong type"),
            std::string::npos);
  EXPECT_NE(error({{"input_size", 224}, {"resize_size", 100}}).find("preset.resize_size"),
            std::string::npos);
  EXPECT_NE(error(42).find("expected a preset name"), std::string::npos);
}

TEST(Preset, ConstantFrameGivesTheNormalisedValue) {
  const cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(51, 102, 204));
  const Preset& p = preset_by_name("vip");
  const cv::Mat blob = preprocess(frame, p);
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[0], 1);
  EXPECT_EQ(blob.size[1], 3);
  EXPECT_EQ(blob.size[2], 224);
  EXPECT_EQ(blob.size[3], 224);
  const double values[3] = {51, 102, 204};
  for (int c = 0; c < 3; ++c) {
    const double expected = (values[c] / 255.0 - p.mean[c]) / p.std[c];
    double lo, hi;
    cv::minMaxLoc(plane(blob, c), &lo, &hi);
    EXPECT_NEAR(lo, expected, 1e-4);
    EXPECT_NEAR(hi, expected, 1e-4);
  }
  // BGR order swaps the planes.
  Preset bgr = p;
  bgr.bgr = true;
  const cv::Mat swapped = preprocess(frame, bgr);
  EXPECT_NEAR(plane(swapped, 0).at<float>(5, 5), (204 / 255.0 - p.mean[2]) / p.std[2], 1e-4);
}

TEST(Preset, CentreCropTakesTheMiddleOfTheShorterSideResize) {
  // Left and right quarters black, middle white. Resize(256) keeps 512x256, CenterCrop(224)
  // takes columns 144..367: all white. Squashing keeps the black borders.
  cv::Mat frame(256, 512, CV_8UC3, cv::Scalar::all(0));
  frame(cv::Rect(128, 0, 256, 256)).setTo(cv::Scalar::all(255));
  Preset p = preset_by_name("resnet50");
  p.scale = 1.0f;
  p.mean = {0, 0, 0};
  p.std = {1, 1, 1};
  const cv::Mat crop = preprocess(frame, p);
  double lo, hi;
  cv::minMaxLoc(plane(crop, 0), &lo, &hi);
  EXPECT_NEAR(lo, 255.0, 1e-3);
  p.resize = ResizeMode::kSquash;
  const cv::Mat squash = preprocess(frame, p);
  EXPECT_NEAR(plane(squash, 0).at<float>(100, 2), 0.0, 1e-3);
  EXPECT_NEAR(plane(squash, 0).at<float>(100, 112), 255.0, 1e-3);
}

TEST(Preset, RejectsBadImages) {
  EXPECT_THROW(preprocess(cv::Mat(), preset_by_name("vip")), std::invalid_argument);
  EXPECT_THROW(preprocess(cv::Mat(10, 10, CV_8UC1), preset_by_name("vip")), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::encode
