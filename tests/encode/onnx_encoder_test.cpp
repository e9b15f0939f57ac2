/// @file The ONNX encoder on a real exported ResNet-50 (random weights, VIP preset) made by the
/// encode_export_parity ctest fixture; the path comes in UVD_TEST_ONNX_MODEL.

#include "daemon/encode/onnx_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "daemon/encode/pixel_encoder.h"
#include "tests/encode/model_fixture.h"
#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

namespace fs = std::filesystem;
using testing::exported_model;

std::string model_path() { return exported_model("UVD_TEST_ONNX_MODEL"); }
nlohmann::json sidecar_json() { return testing::sidecar_of(model_path()); }
std::string model_with_sidecar(const std::string& name, const std::string& sidecar_text) {
  return testing::model_with_sidecar(model_path(), "onnx_" + name, sidecar_text);
}
std::string load_error(const std::string& path) { return testing::load_error<OnnxEncoder>(path); }

class OnnxEncoderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { encoder_ = new OnnxEncoder(model_path(), {2, 16}); }
  static void TearDownTestSuite() { delete encoder_; }
  static OnnxEncoder* encoder_;
};
OnnxEncoder* OnnxEncoderTest::encoder_ = nullptr;

TEST_F(OnnxEncoderTest, LoadsWithTheSidecar) {
  EXPECT_EQ(encoder_->dim(), 1024);
  EXPECT_EQ(encoder_->sidecar().preset.name, "vip");
  EXPECT_EQ(encoder_->name(), "onnx:" + model_path());
  EXPECT_EQ(encoder_->fingerprint().size(), 16u);
  EXPECT_NE(encoder_->fingerprint(), PixelEncoder().fingerprint());
}

TEST_F(OnnxEncoderTest, BatchSizeDoesNotChangeEmbeddings) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 5; ++i) frames.push_back(testing::textured_image(200 + 40 * i, 180, i));
  const Embeddings batched = encoder_->encode(frames);
  for (int i = 0; i < 5; ++i) {
    const Embedding single = encoder_->encode_one(frames[static_cast<std::size_t>(i)]);
    const double rel = (batched.row(i).transpose() - single).norm() / single.norm();
    EXPECT_LT(rel, 1e-5) << i;
  }
  // Different images, different embeddings.
  EXPECT_GT((batched.row(0) - batched.row(1)).norm(), 1e-3 * batched.row(0).norm());
}

TEST_F(OnnxEncoderTest, ConcurrentCallersGetTheSameResults) {
  // Several threads embed at once, round after round, single images and batches of two of
  // different sizes; every result must equal the serial one.
  constexpr int kThreads = 4;
  constexpr int kRounds = 3;
  std::vector<cv::Mat> images;
  for (int i = 0; i < kThreads; ++i)
    images.push_back(testing::textured_image(200 + 40 * i, 260 - 30 * i, 20 + i));
  const Embeddings serial = encoder_->encode(images);

  const auto relative_error = [](const Embedding& got, const Embedding& want) -> double {
    return (got - want).norm() / want.norm();
  };
  std::atomic<int> waiting{kThreads};
  std::vector<double> worst(kThreads, 0.0);
  std::vector<std::string> failures(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      --waiting;
      while (waiting > 0) std::this_thread::yield();  // start together
      try {
        for (int round = 0; round < kRounds; ++round) {
          const int a = (t + round) % kThreads;
          const int b = (t + round + 1) % kThreads;
          if ((t + round) % 2 == 0) {
            const Embedding one = encoder_->encode_one(images[a]);
            worst[t] = std::max(worst[t], relative_error(one, serial.row(a).transpose()));
          } else {
            const Embeddings two = encoder_->encode({images[a], images[b]});
            worst[t] = std::max(
                {worst[t], relative_error(two.row(0).transpose(), serial.row(a).transpose()),
                 relative_error(two.row(1).transpose(), serial.row(b).transpose())});
          }
        }
      } catch (const std::exception& e) {
        failures[t] = e.what();
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(failures[t], "") << "thread " << t;
    EXPECT_LT(worst[t], 1e-5) << "thread " << t;
  }
}

TEST(OnnxEncoderFingerprint, DependsOnModelBytesAndPreprocessingOnly) {
  const std::string base = sidecar_json().dump();
  nlohmann::json squash = sidecar_json();
  squash["preset"] = "vip-squash";
  nlohmann::json renamed = sidecar_json();
  renamed["preset"] = {{"base", "vip"}, {"name", "my-vip"}, {"source", "same numbers"}};
  const OnnxEncoder same(model_with_sidecar("same", base), {});
  const OnnxEncoder other(model_with_sidecar("squash", squash.dump()), {});
  const OnnxEncoder alias(model_with_sidecar("alias", renamed.dump()), {});
  const OnnxEncoder original(model_path(), {});
  EXPECT_EQ(same.fingerprint(), original.fingerprint());
  EXPECT_EQ(alias.fingerprint(), original.fingerprint());
  EXPECT_NE(other.fingerprint(), original.fingerprint());
}

TEST(OnnxEncoderErrors, SidecarProblemsAreNamed) {
  nlohmann::json wrong_dim = sidecar_json();
  wrong_dim["dim"] = 512;
  nlohmann::json wrong_output = sidecar_json();
  wrong_output["output"] = "logits";
  nlohmann::json wrong_size = sidecar_json();
  wrong_size["input_size"] = 256;
  nlohmann::json no_dim = sidecar_json();
  no_dim.erase("dim");
  nlohmann::json bad_preset = sidecar_json();
  bad_preset["preset"] = "alexnet";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {model_with_sidecar("dim", wrong_dim.dump()), "the sidecar says dim 512"},
      {model_with_sidecar("output", wrong_output.dump()), "forward pass failed"},
      {model_with_sidecar("size", wrong_size.dump()), "input_size: 256 but preset 'vip'"},
      {model_with_sidecar("nodim", no_dim.dump()), "dim: missing"},
      {model_with_sidecar("preset", bad_preset.dump()), "unknown name 'alexnet'"},
      {model_with_sidecar("json", "{ not json"), "not valid JSON"},
  };
  for (const auto& [path, reason] : cases)
    EXPECT_NE(load_error(path).find(reason), std::string::npos) << load_error(path);

  const fs::path lonely = fs::path(::testing::TempDir()) / "uvd_onnx_lonely";
  fs::create_directories(lonely);
  fs::remove(lonely / "m.onnx");  // a link left by another checkout may dangle
  fs::create_symlink(model_path(), lonely / "m.onnx");
  EXPECT_NE(load_error((lonely / "m.onnx").string()).find("cannot open file"), std::string::npos);
}

TEST(OnnxEncoderErrors, TruncatedModelIsRejected) {
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_onnx_truncated";
  fs::create_directories(dir);
  {
    std::ifstream in(model_path(), std::ios::binary);
    std::vector<char> head(200000);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(dir / "model.onnx", std::ios::binary).write(head.data(), in.gcount());
  }
  std::ofstream(dir / "model.json") << sidecar_json().dump();
  EXPECT_NE(load_error((dir / "model.onnx").string()).find("cannot import"), std::string::npos)
      << load_error((dir / "model.onnx").string());
}

}  // namespace
}  // namespace uvd::encode
