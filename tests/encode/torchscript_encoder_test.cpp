/// @file The TorchScript encoder on a real exported ViT (DINOv2 ViT-B/14 architecture, random
/// weights, dinov2 preset) made by the encode_export_parity_dinov2 ctest fixture; the path comes
/// in UVD_TEST_TORCHSCRIPT_MODEL. Parity with PyTorch itself is that fixture's check.

#include "daemon/encode/torchscript_encoder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "daemon/encode/onnx_encoder.h"
#include "tests/encode/model_fixture.h"
#include "tests/fixtures/test_media.h"

namespace uvd::encode {
namespace {

namespace fs = std::filesystem;

std::string model_path() { return testing::exported_model("UVD_TEST_TORCHSCRIPT_MODEL"); }
nlohmann::json sidecar_json() { return testing::sidecar_of(model_path()); }
std::string model_with_sidecar(const std::string& name, const std::string& sidecar_text) {
  return testing::model_with_sidecar(model_path(), "torchscript_" + name, sidecar_text);
}
std::string load_error(const std::string& path) {
  return testing::load_error<TorchScriptEncoder>(path);
}

TEST(TorchScriptEncoder, LoadsThroughTheFactoryWithTheSidecar) {
  const auto encoder = make_encoder("torchscript:" + model_path(), {2, 4});
  EXPECT_EQ(encoder->dim(), 768);
  EXPECT_EQ(encoder->name(), "torchscript:" + model_path());
  EXPECT_EQ(encoder->fingerprint().size(), 16u);
  EXPECT_EQ(dynamic_cast<const TorchScriptEncoder&>(*encoder).sidecar().preset.name, "dinov2");
}

TEST(TorchScriptEncoder, BatchSizeDoesNotChangeEmbeddings) {
  TorchScriptEncoder encoder(model_path(), {2, 3});
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(testing::textured_image(260 + 30 * i, 200, i));
  const Embeddings batched = encoder.encode(frames);  // batches of 3 and 1
  ASSERT_EQ(batched.rows(), 4);
  for (int i = 0; i < 4; ++i) {
    const Embedding single = encoder.encode_one(frames[static_cast<std::size_t>(i)]);
    EXPECT_LT((batched.row(i).transpose() - single).norm() / single.norm(), 1e-5) << i;
  }
  EXPECT_GT((batched.row(0) - batched.row(1)).norm(), 1e-3 * batched.row(0).norm());
}

TEST(TorchScriptEncoder, FingerprintDependsOnModelBytesAndPreprocessingOnly) {
  nlohmann::json native = sidecar_json();
  native["preset"] = "dinov2-native";
  nlohmann::json renamed = sidecar_json();
  renamed["preset"] = {{"base", "dinov2"}, {"name", "my-dinov2"}, {"source", "same numbers"}};
  const TorchScriptEncoder original(model_path(), {});
  EXPECT_EQ(TorchScriptEncoder(model_with_sidecar("alias", renamed.dump()), {}).fingerprint(),
            original.fingerprint());
  EXPECT_NE(TorchScriptEncoder(model_with_sidecar("native", native.dump()), {}).fingerprint(),
            original.fingerprint());
}

TEST(TorchScriptEncoder, ProblemsAreNamed) {
  nlohmann::json wrong_dim = sidecar_json();
  wrong_dim["dim"] = 512;
  nlohmann::json wrong_size = sidecar_json();
  wrong_size["preset"] = {{"base", "dinov2"}, {"input_size", 160}, {"resize_size", 160}};
  wrong_size["input_size"] = 160;
  nlohmann::json no_output = sidecar_json();
  no_output.erase("output");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {model_with_sidecar("dim", wrong_dim.dump()),
       "output has shape 2 x 768, the sidecar says 2 x dim 512"},
      // A 160 x 160 input gives the ViT another number of tokens than its position embedding.
      {model_with_sidecar("size", wrong_size.dump()),
       "forward pass failed for a batch of 2: RuntimeError: The size of tensor"},
      {model_with_sidecar("nooutput", no_output.dump()), "output: missing"},
      {"/nonexistent/model.pt", "model file not found"},
  };
  for (const auto& [path, reason] : cases)
    EXPECT_NE(load_error(path).find(reason), std::string::npos) << load_error(path);

  // Not a TorchScript archive: the first bytes of the model.
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_torchscript_truncated";
  fs::create_directories(dir);
  {
    std::ifstream in(model_path(), std::ios::binary);
    std::vector<char> head(100000);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(dir / "model.pt", std::ios::binary).write(head.data(), in.gcount());
  }
  std::ofstream(dir / "model.json") << sidecar_json().dump();
  const std::string truncated = load_error((dir / "model.pt").string());
  EXPECT_NE(truncated.find("libtorch cannot load the model"), std::string::npos) << truncated;
  EXPECT_EQ(truncated.find('\n'), std::string::npos) << "one line, no C++ backtrace";

  EXPECT_NE(load_error(model_with_sidecar("nosidecar", "")).find("sidecar"), std::string::npos);
  try {
    make_encoder("torchscript:");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing the model path after 'torchscript:'"),
              std::string::npos)
        << e.what();
  }
}

// The plugin is found next to the program (here the build tree's lib/), or in $UVD_PLUGIN_DIR;
// a program without it names every place it tried.
TEST(TorchScriptEncoder, ProgramsLoadThePluginOnlyWhereTheyFindIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_torchscript_lonely" / "bin";
  fs::create_directories(dir);
  fs::copy_file(UVD_CLI, dir / "uvd", fs::copy_options::overwrite_existing);
  const std::string frames = (dir / "frames").string();
  fs::create_directories(frames);
  cv::imwrite(frames + "/0.png", testing::textured_image(64, 48, 1));
  const std::string embed = " embed --quiet --encoder torchscript:" + model_path() + " --frames " +
                            frames + " --out " + (dir / "e.npy").string();
  const auto run = [](const std::string& command) {
    const int status =
        std::system((command + " 2>" + ::testing::TempDir() + "/ts_err.txt").c_str());
    std::ifstream err(::testing::TempDir() + "/ts_err.txt");
    return std::make_pair(WEXITSTATUS(status),
                          std::string(std::istreambuf_iterator<char>(err), {}));
  };
  const auto [lonely_rc, lonely_err] = run((dir / "uvd").string() + embed);
  EXPECT_EQ(lonely_rc, 2);
  EXPECT_NE(lonely_err.find("cannot load the TorchScript runtime libuvd_torchscript.so; tried:"),
            std::string::npos)
      << lonely_err;
  EXPECT_NE(lonely_err.find((dir.parent_path() / "lib" / "libuvd_torchscript.so").string()),
            std::string::npos)
      << lonely_err;
  const auto [env_rc, env_err] = run("UVD_PLUGIN_DIR=" + std::string(UVD_PLUGIN_BUILD_DIR) + " " +
                                     (dir / "uvd").string() + embed);
  EXPECT_EQ(env_rc, 0) << env_err;
  EXPECT_TRUE(fs::exists(dir / "e.npy"));
}

}  // namespace
}  // namespace uvd::encode
