/// @file read_image_file: real files written by OpenCV, missing, empty and non-image files.

#include "daemon/encode/image_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

TEST(ImageFile, ReadsPngAndNamesThePathInErrors) {
  const std::string dir = ::testing::TempDir() + "/uvd_decode_files";
  std::filesystem::create_directories(dir);
  const cv::Mat rgb = testing::textured_image(40, 30, 5);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imwrite(dir + "/ok.png", bgr);
  EXPECT_EQ(cv::norm(read_image_file(dir + "/ok.png"), rgb, cv::NORM_INF), 0.0);
  std::ofstream(dir + "/empty.png").close();
  std::ofstream(dir + "/text.png") << "not an image";
  for (const auto& [name, reason] :
       std::vector<std::pair<std::string, std::string>>{{"missing.png", "cannot open"},
                                                        {"empty.png", "empty file"},
                                                        {"text.png", "not a JPEG or PNG"}}) {
    try {
      read_image_file(dir + "/" + name);
      ADD_FAILURE() << name;
    } catch (const proto::DecodeError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace uvd::encode
