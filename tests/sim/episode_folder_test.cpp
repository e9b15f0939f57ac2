/// @file The episode folder format: written, then read back by the same module.

#include "sim/episode_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/encode/frame_source.h"
#include "daemon/io/npy.h"
#include "sim/episode.h"
#include "tests/sim/sim_fixture.h"

namespace uvd::sim {
namespace {

namespace fs = std::filesystem;
using testing::changed_pixels;
using testing::shared;

TEST(Dataset, EpisodeFolderIsReadableBack) {
  EpisodeSpec spec;
  spec.order = {Subtask::kLightSwitch, Subtask::kMicrowave};
  spec.seed = 4;
  const Episode episode = run_expert_episode(shared().env, shared().renderer, spec);
  ASSERT_TRUE(episode.success());
  const fs::path dir =
      fs::temp_directory_path() / ("uvd_sim_dataset_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_episode(episode, (dir / "png").string(), VideoFormat::kPng);
  write_episode(episode, (dir / "mp4").string(), VideoFormat::kMp4);

  const auto actions =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/actions.npy").string()));
  EXPECT_EQ(actions.rows(), episode.size());
  EXPECT_EQ(actions.cols(), Action::kSize);
  EXPECT_FLOAT_EQ(actions(3, 1), episode.actions(3, 1));
  const auto proprio =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/proprio.npy").string()));
  EXPECT_EQ(proprio.rows(), episode.size());
  EXPECT_EQ(proprio.cols(), static_cast<int>(proprio_fields().size()));
  const auto objects =
      std::get<Embeddings>(io::read_embeddings_npy((dir / "png/object_state.npy").string()));
  EXPECT_EQ(objects.cols(), static_cast<int>(object_state_fields().size()));

  std::ifstream meta_file(dir / "png/meta.json");
  const nlohmann::json meta = nlohmann::json::parse(meta_file);
  EXPECT_EQ(meta["task_order"], nlohmann::json({"light_switch", "microwave"}));
  EXPECT_EQ(meta["seed"], 4);
  EXPECT_EQ(meta["completion_steps"][0], *episode.completion_steps[0]);
  EXPECT_EQ(meta["num_steps"], episode.size());

  auto frames = encode::open_frames_dir((dir / "png/frames").string());
  int count = 0;
  while (auto frame = frames->next()) {
    if (count == 10) {
      EXPECT_EQ(cv::norm(frame->rgb, episode.frames[10], cv::NORM_INF), 0) << "PNG is lossless";
    }
    ++count;
  }
  EXPECT_EQ(count, episode.size());
  auto video = encode::open_video((dir / "mp4/video.mp4").string());
  count = 0;
  while (video->next()) ++count;
  EXPECT_EQ(count, episode.size());

  // read_episode gives back what write_episode wrote (PNG frames exactly; MP4 as many frames).
  const Episode png = read_episode((dir / "png").string());
  EXPECT_EQ(png.order, episode.order);
  EXPECT_EQ(png.seed, episode.seed);
  EXPECT_EQ(png.completion_steps, episode.completion_steps);
  EXPECT_TRUE(png.actions == episode.actions);
  EXPECT_TRUE(png.proprio == episode.proprio);
  EXPECT_TRUE(png.object_state == episode.object_state);
  ASSERT_EQ(png.size(), episode.size());
  EXPECT_EQ(cv::norm(png.frames[10], episode.frames[10], cv::NORM_INF), 0);
  EXPECT_EQ(read_episode((dir / "mp4").string()).size(), episode.size());

  // The dataset index, written and read by the same pair.
  write_dataset_index(dir.string(), {dataset_entry(episode, "png"), dataset_entry(episode, "mp4")});
  const std::vector<DatasetEntry> index = read_dataset_index(dir.string());
  ASSERT_EQ(index.size(), 2u);
  EXPECT_EQ(index[1].folder, "mp4");
  EXPECT_EQ(index[0].task_order, "light_switch,microwave");
  EXPECT_EQ(index[0].seed, 4u);
  EXPECT_EQ(index[0].num_steps, episode.size());
  EXPECT_TRUE(index[0].success);

  // A folder whose actions disagree with meta.json is refused, naming the file.
  fs::copy_file(dir / "png/object_state.npy", dir / "png/actions.npy",
                fs::copy_options::overwrite_existing);
  try {
    read_episode((dir / "png").string());
    FAIL() << "actions.npy of the wrong width accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("actions.npy"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace uvd::sim
