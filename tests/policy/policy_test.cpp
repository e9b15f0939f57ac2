/// @file The policy package's parts on real data: goal labels from the core's decomposition and
/// baselines, the MLP's interface, the model on disk and its encoder check.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "clients/policy/goal_labels.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/table_sweep.h"
#include "clients/policy/trainer.h"
#include "daemon/core/decompose.h"
#include "daemon/encode/encoder.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;

// A demonstration of T frames with piecewise-constant-velocity embeddings (three segments).
Demo synthetic_demo(int frames, std::uint64_t seed) {
  Demo demo;
  demo.folder = "synthetic";
  demo.order = {"microwave"};
  demo.seed = seed;
  demo.embeddings = Embeddings::Zero(frames, 8);
  for (int t = 0; t < frames; ++t) {
    const int segment = 3 * t / frames;
    demo.embeddings(t, segment) = static_cast<float>(t - segment * (frames / 3));
  }
  demo.actions = FrameMatrix::Random(frames, 4);
  demo.proprio = FrameMatrix::Random(frames, 8);
  demo.completions = {frames / 3, 2 * frames / 3};
  return demo;
}

TEST(GoalLabels, ParseEveryMethodAndRejectBadOnes) {
  for (const std::string name : {"final", "uvd", "uniform:15", "random", "oracle"}) {
    EXPECT_EQ(parse_label_method(name, "--labels").name(), name);
  }
  for (const std::string bad : {"", "uvd2", "uniform", "uniform:", "uniform:0", "uniform:3x"}) {
    try {
      parse_label_method(bad, "--labels");
      FAIL() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--labels"), std::string::npos) << e.what();
    }
  }
}

TEST(GoalLabels, EachMethodLabelsEveryFrameWithAGoalAtOrAfterIt) {
  const Demo demo = synthetic_demo(120, 7);
  const DecomposeParams params;
  const int last = demo.size() - 1;
  // final: the last frame everywhere.
  for (int g : goal_frames(demo, {LabelKind::kFinal, 0}, params, 0)) EXPECT_EQ(g, last);
  // uvd: the core's decomposition, relabeled by the core.
  const std::vector<int> subgoals = decompose(demo.embeddings, params);
  const std::vector<int> index = relabel(subgoals, demo.size());
  const std::vector<int> uvd = goal_frames(demo, {LabelKind::kUvd, 0}, params, 0);
  ASSERT_GT(subgoals.size(), 1u);
  for (int t = 0; t < demo.size(); ++t) EXPECT_EQ(uvd[t], subgoals[index[t]]) << t;
  // uniform:W: within W frames after t (the last frame at the end).
  const std::vector<int> uniform = goal_frames(demo, {LabelKind::kUniform, 10}, params, 3);
  for (int t = 0; t < demo.size(); ++t) {
    EXPECT_GT(uniform[t], std::min(t, last - 1)) << t;
    EXPECT_LE(uniform[t], std::min(t + 10, last)) << t;
  }
  // random: 3-5 frames plus the last, seeded.
  const std::vector<int> random = demo_subgoals(demo, {LabelKind::kRandom, 0}, params, 5);
  EXPECT_GE(random.size(), 4u);
  EXPECT_LE(random.size(), 6u);
  EXPECT_EQ(random.back(), last);
  EXPECT_EQ(random, demo_subgoals(demo, {LabelKind::kRandom, 0}, params, 5));
  // oracle: the ground-truth completions plus the last frame.
  EXPECT_EQ(demo_subgoals(demo, {LabelKind::kOracle, 0}, params, 0),
            (std::vector<int>{40, 80, last}));
  for (const LabelKind kind : {LabelKind::kRandom, LabelKind::kOracle}) {
    const std::vector<int> goals = goal_frames(demo, {kind, 0}, params, 5);
    for (int t = 0; t < demo.size(); ++t) EXPECT_GE(goals[t], t);
  }
}

TEST(Policy, ChecksInputSizesAndSurvivesSaveAndLoadWithItsCard) {
  auto encoder = encode::make_encoder("pixel");
  const PolicyDims dims{encoder->dim(), 8, 4};
  // A briefly trained policy (so the BatchNorm statistics and normalisation are not defaults).
  std::vector<Demo> demos = {synthetic_demo(60, 1)};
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

TEST(TableSweep, EachPartitionTrainsAllButTheHeldOutOrders) {
  std::set<std::vector<int>> partitions;
  for (int p = 0; p < 3; ++p) {
    const std::vector<int> train = training_order_indices(24, 8, 0, p);
    ASSERT_EQ(train.size(), 16u);
    EXPECT_TRUE(std::is_sorted(train.begin(), train.end()));
    EXPECT_EQ(std::set<int>(train.begin(), train.end()).size(), 16u);
    EXPECT_GE(train.front(), 0);
    EXPECT_LT(train.back(), 24);
    EXPECT_EQ(train, training_order_indices(24, 8, 0, p));  // seeded
    partitions.insert(train);
  }
  EXPECT_EQ(partitions.size(), 3u);  // the partitions differ
}

TEST(TableSweep, RefusesImpossibleSpecsNamingTheField) {
  SweepSpec spec;
  spec.methods = {parse_label_method("uvd", "--methods")};
  validate(spec);
  spec.held_out = 24;
  try {
    validate(spec);
    FAIL() << "24 of 24 orders held out was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("held_out"), std::string::npos) << e.what();
  }
  spec.held_out = 8;
  spec.demos_per_order = 900;  // would share seeds with the conditioning demonstrations
  EXPECT_THROW(validate(spec), std::invalid_argument);
  spec.demos_per_order = 4;
  spec.methods.clear();
  EXPECT_THROW(validate(spec), std::invalid_argument);
}

TEST(TableSweep, EveryOrderIsRolledOutOnceAsInDomainOrOutOfDomain) {
  SweepSpec spec;
  spec.task_set = {sim::Subtask::kLightSwitch, sim::Subtask::kMicrowave};  // 2 orders
  spec.partitions = 2;
  spec.held_out = 1;
  spec.demos_per_order = 1;
  spec.methods = {parse_label_method("final", "--methods"), parse_label_method("uvd", "--methods")};
  spec.train.steps = 2;
  spec.train.batch_size = 8;
  spec.width = spec.height = 48;
  spec.rollout_max_steps = 5;
  auto encoder = encode::make_encoder("pixel");
  int cells_done = 0;
  const SweepResult r = run_sweep(spec, *encoder, {}, [&](const SweepCell&) { ++cells_done; });
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_EQ(cells_done, 4);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].method, "final");
  EXPECT_EQ(r.demos, 4);  // per order: 1 training + 1 conditioning demonstration
  for (const SweepCell& c : r.cells) {
    EXPECT_EQ(c.in_domain.rollouts, 1) << c.method << " p" << c.partition;
    EXPECT_EQ(c.out_of_domain.rollouts, 1) << c.method << " p" << c.partition;
    ASSERT_EQ(c.training_orders.size(), 1u);
    ASSERT_EQ(c.held_out_orders.size(), 1u);
    EXPECT_NE(c.training_orders[0], c.held_out_orders[0]);
    EXPECT_EQ(c.in_domain.subtasks, 2);
  }
  EXPECT_EQ(r.cells[0].training_orders, r.cells[2].training_orders);  // same partition, 2 methods
  EXPECT_GT(r.policy_ms.size(), 0u);
}

}  // namespace
}  // namespace uvd::policy
