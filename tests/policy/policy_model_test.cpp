/// @file The MLP's interface (policy), training on a tiny set (trainer), and the model on disk with
/// its encoder check (policy_model).

#include "clients/policy/policy_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "clients/policy/trainer.h"
#include "clients/policy/training_set.h"
#include "daemon/encode/encoder.h"
#include "tests/policy/synthetic_demo.h"

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;
using testing::synthetic_demo;

TEST(Policy, ChecksInputSizesAndSurvivesSaveAndLoadWithItsCard) {
  auto encoder = encode::make_encoder("pixel");
  const PolicyDims dims{encoder->dim(), 8, 4};
  // A briefly trained policy (so the BatchNorm statistics and normalisation are not defaults).
  std::vector<EmbeddedEpisode> demos = {synthetic_demo(60, 1)};
  demos[0].embeddings = Embeddings::Random(60, dims.embedding_dim);
  const TrainingSet data = make_training_set(demos, {LabelKind::kFinal, 0}, {}, 0);
  Policy policy(dims, 3);
  TrainOptions options;
  options.steps = 5;
  options.batch_size = 16;
  const TrainResult result = train_policy(policy, data, options);
  ASSERT_EQ(result.losses.size(), 5u);

  const Embedding o = Embedding::Random(dims.embedding_dim),
                  g = Embedding::Random(dims.embedding_dim);
  const Eigen::VectorXf p = Eigen::VectorXf::Random(8);
  const Eigen::VectorXf action = policy.act(o, g, p);
  ASSERT_EQ(action.size(), 4);
  // Tanh scaled by the largest |action| of the data (here 1).
  EXPECT_LE(action.cwiseAbs().maxCoeff(), 1.0f);
  try {
    policy.act(o, g, Eigen::VectorXf::Zero(9));
    FAIL() << "wrong proprio size accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("proprio"), std::string::npos) << e.what();
  }

  const fs::path dir = fs::temp_directory_path() / ("uvd_policy_model_" + std::to_string(getpid()));
  ModelCard card;
  card.encoder = encoder->name();
  card.encoder_fingerprint = encoder->fingerprint();
  card.dims = dims;
  card.labels = "final";
  save_policy_model(dir.string(), policy, card, result.losses);
  EXPECT_TRUE(fs::exists(dir / "loss_curve.png"));
  PolicyModel loaded = load_policy_model(dir.string(), *encoder);
  EXPECT_EQ(loaded.card.labels, "final");
  EXPECT_TRUE(loaded.policy.act(o, g, p).isApprox(action, 1e-6f));
  // An untrained policy acts differently (so the comparison above means something).
  EXPECT_FALSE(Policy(dims, 4).act(o, g, p).isApprox(action, 1e-3f));

  // A model trained with another encoder is refused by fingerprint.
  nlohmann::json j;
  std::ifstream(dir / "card.json") >> j;
  j["encoder"] = "onnx:/models/other.onnx";
  j["encoder_fingerprint"] = "0123456789abcdef";
  std::ofstream(dir / "card.json") << j.dump();
  try {
    load_policy_model(dir.string(), *encoder);
    FAIL() << "model of another encoder accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("0123456789abcdef"), std::string::npos) << what;
    EXPECT_NE(what.find(encoder->fingerprint()), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

TEST(Policy, IgnoredProprioEntriesChangeNoActionBeforeOrAfterSaveAndLoad) {
  auto encoder = encode::make_encoder("pixel");
  const PolicyDims dims{encoder->dim(), 8, 4};
  std::vector<EmbeddedEpisode> demos = {synthetic_demo(60, 1)};
  demos[0].embeddings = Embeddings::Random(60, dims.embedding_dim);
  demos[0].proprio = FrameMatrix::Random(60, 8);
  const TrainingSet data = make_training_set(demos, {LabelKind::kFinal, 0}, {}, 0);
  TrainOptions options;
  options.steps = 5;
  options.batch_size = 16;
  options.proprio_ignore = {3, 4, 5};
  Policy policy(dims, 3);
  train_policy(policy, data, options);
  Policy sees_all(dims, 3);
  options.proprio_ignore.clear();
  train_policy(sees_all, data, options);

  const Embedding o = Embedding::Random(dims.embedding_dim),
                  g = Embedding::Random(dims.embedding_dim);
  const Eigen::VectorXf p = Eigen::VectorXf::Random(8);
  Eigen::VectorXf other_velocity = p, other_position = p;
  other_velocity.segment(3, 3) += Eigen::VectorXf::Constant(3, 5.0f);
  other_position[0] += 5.0f;
  const Eigen::VectorXf action = policy.act(o, g, p);
  EXPECT_TRUE(policy.act(o, g, other_velocity).isApprox(action, 1e-6f));
  EXPECT_FALSE(policy.act(o, g, other_position).isApprox(action, 1e-3f));
  // Without the mask the same change of the entries does change the action.
  EXPECT_FALSE(sees_all.act(o, g, other_velocity).isApprox(sees_all.act(o, g, p), 1e-3f));

  const fs::path dir = fs::temp_directory_path() / ("uvd_policy_mask_" + std::to_string(getpid()));
  ModelCard card;
  card.encoder = encoder->name();
  card.encoder_fingerprint = encoder->fingerprint();
  card.dims = dims;
  card.labels = "final";
  card.proprio_ignored = {3, 4, 5};
  save_policy_model(dir.string(), policy, card, {});
  PolicyModel loaded = load_policy_model(dir.string(), *encoder);
  EXPECT_EQ(loaded.card.proprio_ignored, (std::vector<int>{3, 4, 5}));
  EXPECT_TRUE(loaded.policy.act(o, g, other_velocity).isApprox(action, 1e-6f));
  fs::remove_all(dir);

  options.proprio_ignore = {8};
  try {
    train_policy(policy, data, options);
    FAIL() << "an entry beyond the proprioception was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("proprio_ignore: entry 8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uvd::policy
