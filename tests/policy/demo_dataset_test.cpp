/// @file load_dataset: a hand-written dataset (no index.json) embedded from its frames; stored
/// embeddings used only for the encoder that made them; labels that need ground truth refused
/// without it; every problem named; another encoder's embeddings attached for UVD's subgoals; and
/// the sim's own episode folders read as before.

#include "clients/policy/demo_dataset.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "clients/policy/goal_labels.h"
#include "daemon/encode/encoder.h"
#include "proto_lcm/image_codec.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"
#include "sim/kitchen_env.h"
#include "tests/policy/hand_dataset.h"

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;

using testing::Frames;
using testing::TempDir;
using testing::write_hand_episode;
using testing::write_matrix;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void write_stored_embeddings(const fs::path& episode, const Embeddings& values,
                             const encode::Encoder& encoder, const std::string& fingerprint) {
  write_matrix(episode / "embeddings.npy", values);
  std::ofstream(episode / "embeddings.encoder.json") << nlohmann::json(
      {{"encoder",
        {{"name", encoder.name()}, {"dim", values.cols()}, {"fingerprint", fingerprint}}}});
}

TEST(LoadDataset, HandWrittenEpisodesInNaturalOrderEmbeddedFromTheirFrames) {
  TempDir tmp("uvd_load_hand");
  write_hand_episode(tmp.path, "ep10", 9, 7, 3, Frames::kVideo);
  write_hand_episode(tmp.path, "ep2", 12, 7, 3, Frames::kPng,
                     {{"task_order", "open drawer,pick cup"}, {"seed", 5}});
  fs::create_directories(tmp.path / "notes");   // no episode file: not an episode
  fs::create_directories(tmp.path / ".cache");  // hidden
  // float64 actions are read as float32.
  const FrameMatrix actions = testing::ramp(12, 7);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wide =
      actions.cast<double>();
  testing::write_npy(tmp.path / "ep2/actions.npy", "<f8", wide.data(), 8, {12, 7});

  auto encoder = encode::make_encoder("pixel");
  int calls = 0;
  const std::vector<EmbeddedEpisode> demos =
      load_dataset(tmp.path.string(), *encoder, [&](int, int total) {
        ++calls;
        EXPECT_EQ(total, 2);
      });
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(calls, 2);
  const EmbeddedEpisode& a = demos[0];
  EXPECT_EQ(a.folder, (tmp.path / "ep2").string());
  EXPECT_EQ(a.order, (std::vector<std::string>{"open drawer", "pick cup"}));
  EXPECT_EQ(a.seed, 5u);
  EXPECT_FALSE(a.has_ground_truth);
  EXPECT_FALSE(a.complete());
  EXPECT_EQ(a.embedded_from, "frames/");
  EXPECT_EQ(a.width, 32);
  EXPECT_EQ(a.height, 24);
  ASSERT_EQ(a.embeddings.rows(), 12);
  EXPECT_EQ(a.embeddings.cols(), encoder->dim());
  EXPECT_TRUE(a.actions.isApprox(actions));
  EXPECT_EQ(a.proprio.cols(), 3);
  // The frames as the policy sees them at run time: through the wire codec.
  cv::Mat frame;
  cv::cvtColor(cv::imread((tmp.path / "ep2/frames/000004.png").string()), frame, cv::COLOR_BGR2RGB);
  const Embeddings expected = encoder->encode({proto::decode(proto::wire_image(frame))});
  EXPECT_TRUE(a.embeddings.row(4).isApprox(expected.row(0)))
      << "frame 4 not embedded as on the wire";
  EXPECT_EQ(demos[1].embedded_from, "video.mp4");
  EXPECT_EQ(demos[1].size(), 9);
  EXPECT_TRUE(demos[1].order.empty());
}

TEST(LoadDataset, StoredEmbeddingsOfTheEncoderAreUsedAsTheyAre) {
  TempDir tmp("uvd_load_stored");
  auto encoder = encode::make_encoder("pixel");
  write_hand_episode(tmp.path, "only_embeddings", 10, 4, 2, Frames::kNone);
  const Embeddings stored = Embeddings::Constant(10, encoder->dim(), 0.25f);
  write_stored_embeddings(tmp.path / "only_embeddings", stored, *encoder, encoder->fingerprint());
  // With frames too: the stored embeddings win (the frames are not decoded beyond the first).
  write_hand_episode(tmp.path, "both", 10, 4, 2, Frames::kPng);
  write_stored_embeddings(tmp.path / "both", stored, *encoder, encoder->fingerprint());
  const std::vector<EmbeddedEpisode> demos = load_dataset(tmp.path.string(), *encoder);
  ASSERT_EQ(demos.size(), 2u);
  for (const EmbeddedEpisode& d : demos) {
    EXPECT_EQ(d.embedded_from, "embeddings.npy") << d.folder;
    EXPECT_TRUE(d.embeddings.isApprox(stored)) << d.folder;
  }
  EXPECT_EQ(demos[0].width, 32) << "the image size comes from the first frame";
  EXPECT_EQ(demos[1].width, 0) << "no frames, no meta.json image: unknown";
}

TEST(LoadDataset, StoredEmbeddingsOfAnotherEncoderNeedTheFrames) {
  TempDir tmp("uvd_load_other");
  auto encoder = encode::make_encoder("pixel");
  const std::string other = "0123456789abcdef";
  ASSERT_NE(other, encoder->fingerprint());
  write_hand_episode(tmp.path, "ep_frames", 10, 4, 2, Frames::kPng);
  write_stored_embeddings(tmp.path / "ep_frames", Embeddings::Constant(10, 6, 1.0f), *encoder,
                          other);
  // With its frames: embedded from them, the stored ones ignored.
  std::vector<EmbeddedEpisode> demos = load_dataset(tmp.path.string(), *encoder);
  ASSERT_EQ(demos.size(), 1u);
  EXPECT_EQ(demos[0].embedded_from, "frames/");
  EXPECT_EQ(demos[0].embeddings.cols(), encoder->dim());
  // Without: refused, naming both fingerprints.
  fs::remove_all(tmp.path / "ep_frames/frames");
  const std::string error = error_of([&] { load_dataset(tmp.path.string(), *encoder); });
  EXPECT_NE(
      error.find("ep_frames/embeddings.encoder.json: embeddings.npy is of encoder 'pixel' "
                 "(fingerprint " +
                 other + "), but --encoder 'pixel' has fingerprint " + encoder->fingerprint()),
      std::string::npos)
      << error;
}

TEST(LoadDataset, EveryProblemOfTheDatasetIsNamed) {
  TempDir tmp("uvd_load_problems");
  write_hand_episode(tmp.path, "ep_a", 10, 4, 2, Frames::kPng);
  write_hand_episode(tmp.path, "ep_b", 10, 4, 2, Frames::kPng);
  write_hand_episode(tmp.path, "ep_c", 10, 5, 2, Frames::kPng);
  fs::remove(tmp.path / "ep_a/proprio.npy");
  auto encoder = encode::make_encoder("pixel");
  const std::string error = error_of([&] { load_dataset(tmp.path.string(), *encoder); });
  EXPECT_EQ(error.rfind("--data: " + tmp.path.string() + ": 2 problems:", 0), 0u) << error;
  EXPECT_NE(error.find("ep_a/proprio.npy: missing"), std::string::npos) << error;
  EXPECT_NE(error.find("ep_c/actions.npy: 5 columns, but ep_b/actions.npy has 4"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("uvd-policy dataset check"), std::string::npos) << error;
}

TEST(LoadDataset, AttachedSubgoalEmbeddingsOfAnotherEncoderAreWhatUvdDecomposes) {
  TempDir tmp("uvd_load_subgoal");
  write_hand_episode(tmp.path, "a", 30, 4, 2, Frames::kPng);
  write_hand_episode(tmp.path, "b", 40, 4, 2, Frames::kPng);
  auto pixel = encode::make_encoder("pixel");
  auto kitchen = encode::make_encoder("kitchen");
  std::vector<EmbeddedEpisode> demos = load_dataset(tmp.path.string(), *pixel);
  const std::vector<EmbeddedEpisode> by_kitchen = load_dataset(tmp.path.string(), *kitchen);
  ASSERT_EQ(demos.size(), 2u);
  EXPECT_EQ(&demos[1].decomposed(), &demos[1].embeddings) << "nothing attached yet";
  DecomposeParams params;
  params.min_interval = 3;
  ASSERT_NE(decompose(demos[1].embeddings, params), decompose(by_kitchen[1].embeddings, params))
      << "the two encoders must disagree for this test to mean anything";

  demos.erase(demos.begin());  // dropped (train drops failed demos): the rest match by folder
  attach_subgoal_embeddings(demos, tmp.path.string(), *kitchen);
  ASSERT_EQ(demos.size(), 1u);
  EXPECT_EQ(demos[0].embeddings.cols(), pixel->dim()) << "the policy's input is unchanged";
  EXPECT_EQ(demos[0].subgoal_embeddings.cols(), kitchen->dim());
  EXPECT_TRUE(demos[0].subgoal_embeddings.isApprox(by_kitchen[1].embeddings));
  const LabelMethod uvd{LabelKind::kUvd, 0};
  EXPECT_EQ(demo_subgoals(demos[0], uvd, params, 0), decompose(by_kitchen[1].embeddings, params));

  demos[0].folder = "elsewhere";
  const std::string error =
      error_of([&] { attach_subgoal_embeddings(demos, tmp.path.string(), *kitchen); });
  EXPECT_NE(error.find("--subgoal-encoder: elsewhere is not an episode of"), std::string::npos)
      << error;
}

TEST(LoadDataset, OracleLabelsNeedGroundTruth) {
  TempDir tmp("uvd_load_oracle");
  write_hand_episode(tmp.path, "without", 12, 4, 2, Frames::kPng, {{"task_order", {"a", "b"}}});
  write_hand_episode(tmp.path, "with", 12, 4, 2, Frames::kPng,
                     {{"task_order", {"a", "b"}}, {"completion_steps", {4, nullptr}}});
  auto encoder = encode::make_encoder("pixel");
  const std::vector<EmbeddedEpisode> demos = load_dataset(tmp.path.string(), *encoder);
  ASSERT_EQ(demos.size(), 2u);
  const EmbeddedEpisode& with = demos[0];
  const EmbeddedEpisode& without = demos[1];
  ASSERT_EQ(with.folder, (tmp.path / "with").string());
  EXPECT_TRUE(with.has_ground_truth);
  EXPECT_EQ(with.completions, std::vector<int>{4});
  EXPECT_FALSE(with.complete()) << "b never completed";
  const LabelMethod oracle{LabelKind::kOracle, 0};
  EXPECT_EQ(demo_subgoals(with, oracle, {}, 0), (std::vector<int>{4, 11}));
  const std::string error = error_of([&] { demo_subgoals(without, oracle, {}, 0); });
  EXPECT_NE(error.find("oracle labels need the ground-truth completion steps"), std::string::npos)
      << error;
  EXPECT_EQ(demo_subgoals(without, {LabelKind::kFinal, 0}, {}, 0), std::vector<int>{11});
}

// The sim's episode folders (index.json, meta.json with completion steps, object_state.npy)
// load as they did through sim::read_episode.
TEST(LoadDataset, SimEpisodeFoldersLoadAsTheSimReadsThem) {
  TempDir tmp("uvd_load_sim");
  sim::Episode episode;
  episode.order = {sim::Subtask::kMicrowave, sim::Subtask::kLightSwitch};
  episode.seed = 42;
  const int steps = 14;
  for (int t = 0; t < steps; ++t) {
    cv::Mat rgb;
    cv::cvtColor(testing::frame_bgr(t), rgb, cv::COLOR_BGR2RGB);
    episode.frames.push_back(rgb);
  }
  episode.actions = testing::ramp(steps, sim::Action::kSize);
  episode.proprio = testing::ramp(steps, static_cast<int>(sim::proprio_fields().size()));
  episode.object_state = testing::ramp(steps, static_cast<int>(sim::object_state_fields().size()));
  episode.completion_steps = {5, std::nullopt};
  for (const sim::VideoFormat format : {sim::VideoFormat::kPng, sim::VideoFormat::kMp4}) {
    const fs::path dir = tmp.path / (format == sim::VideoFormat::kPng ? "png" : "mp4");
    sim::write_episode(episode, (dir / "episode_00000").string(), format);
    sim::write_dataset_index(dir.string(), {sim::dataset_entry(episode, "episode_00000")});
    auto encoder = encode::make_encoder("pixel");
    const std::vector<EmbeddedEpisode> demos = load_dataset(dir.string(), *encoder);
    ASSERT_EQ(demos.size(), 1u);
    const EmbeddedEpisode before =
        embed_episode(sim::read_episode((dir / "episode_00000").string()), "before", *encoder);
    const EmbeddedEpisode& d = demos[0];
    EXPECT_EQ(d.order, before.order);
    EXPECT_EQ(d.seed, 42u);
    EXPECT_TRUE(d.has_ground_truth);
    EXPECT_EQ(d.completions, before.completions);
    EXPECT_FALSE(d.complete());
    EXPECT_EQ(d.width, before.width);
    EXPECT_EQ(d.height, before.height);
    EXPECT_TRUE(d.embeddings.isApprox(before.embeddings));
    EXPECT_TRUE(d.actions.isApprox(before.actions));
    EXPECT_TRUE(d.proprio.isApprox(before.proprio));
  }
}

}  // namespace
}  // namespace uvd::policy
