/// @file The pixel encoder and the encoder factory.

#include "daemon/encode/encoder.h"

#include <gtest/gtest.h>

#include "daemon/encode/pixel_encoder.h"
#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

std::string factory_error(const std::string& spec, EncoderOptions options = {}) {
  try {
    make_encoder(spec, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PixelEncoder, UnitNormEmbeddingsOfTheDocumentedSize) {
  auto encoder = make_encoder("pixel");
  EXPECT_EQ(encoder->name(), "pixel");
  EXPECT_EQ(encoder->dim(), 32 * 32 * 3);
  EXPECT_EQ(encoder->fingerprint().size(), 16u);
  EXPECT_EQ(encoder->fingerprint(), make_encoder("pixel")->fingerprint());
  std::vector<cv::Mat> frames;
  for (int t = 0; t < 20; ++t) frames.push_back(testing::scene_frame(t * 3, 20, 320, 240));
  const Embeddings e = encoder->encode(frames);
  ASSERT_EQ(e.rows(), 20);
  for (int i = 0; i < e.rows(); ++i) {
    EXPECT_NEAR(e.row(i).norm(), 1.0, 1e-5);
    EXPECT_NEAR(e.row(i).sum(), 0.0, 1e-3);  // mean removed
  }
}

TEST(PixelEncoder, IgnoresBrightnessOffsetButSeesTheScene) {
  PixelEncoder encoder;
  const cv::Mat a = testing::scene_frame(0, 20, 320, 240);
  cv::Mat brighter;
  a.convertTo(brighter, -1, 1.0, 12.0);
  const cv::Mat later = testing::scene_frame(59, 20, 320, 240);
  const Embedding ea = encoder.encode_one(a);
  const double offset = (ea - encoder.encode_one(brighter)).norm();
  const double progress = (ea - encoder.encode_one(later)).norm();
  EXPECT_LT(offset, 0.05);
  EXPECT_GT(progress, 10 * offset);
}

TEST(PixelEncoder, DistanceToTheGoalShrinksAsTheStageProgresses) {
  // While the gripper slides the block (40 %..90 % of stage 0) the scene approaches the stage's
  // end state monotonically.
  PixelEncoder encoder;
  const Embedding goal = encoder.encode_one(testing::scene_frame(19, 20, 320, 240));
  double previous = 1e9;
  for (int t = 9; t <= 18; t += 3) {
    const double d = (encoder.encode_one(testing::scene_frame(t, 20, 320, 240)) - goal).norm();
    EXPECT_LT(d, previous) << t;
    previous = d;
  }
}

TEST(PixelEncoder, BatchingDoesNotChangeResults) {
  auto one = make_encoder("pixel", {0, 1});
  auto many = make_encoder("pixel", {0, 7});
  std::vector<cv::Mat> frames;
  for (int t = 0; t < 15; ++t) frames.push_back(testing::textured_image(90 + t, 70, t));
  EXPECT_EQ((one->encode(frames) - many->encode(frames)).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(many->encode({}).rows(), 0);
}

TEST(PixelEncoder, RejectsNonRgbImages) {
  PixelEncoder encoder;
  EXPECT_THROW(encoder.preprocess(cv::Mat(8, 8, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(encoder.embed({cv::Mat(1, 5, CV_32F)}), std::invalid_argument);
}

TEST(EncoderFactory, ErrorsNameTheSpecAndTheReason) {
  EXPECT_NE(factory_error("resnet").find("encoder 'resnet': unknown kind"), std::string::npos);
  EXPECT_NE(factory_error("onnx:").find("missing the model path"), std::string::npos);
  EXPECT_NE(factory_error("onnx:/nonexistent/model.onnx").find("model file not found"),
            std::string::npos);
  // Where a model comes from (issue 22, part 6).
  EXPECT_NE(factory_error("onnx:vip.onnx").find("deploy/export_encoder.py"), std::string::npos);
  EXPECT_NE(factory_error("pixel", {0, 0}).find("batch_size"), std::string::npos);
  EXPECT_NE(factory_error("pixel", {-1, 4}).find("threads"), std::string::npos);
}

}  // namespace
}  // namespace uvd::encode
