/// @file `uvd-policy dataset check`'s core: a clean hand-written dataset has no problem and the
/// right summary; each kind of problem, made in a copy of it, is named once with its episode and
/// file.

#include "clients/policy/dataset_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tests/policy/hand_dataset.h"

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;

using testing::Frames;
using testing::TempDir;
using testing::write_hand_episode;
using testing::write_matrix;

// Three episodes of 12 steps, A = 7, P = 3: PNG frames, JPEG frames, a video.
void write_clean(const fs::path& dir) {
  write_hand_episode(dir, "ep_a", 12, 7, 3, Frames::kPng,
                     {{"task_order", {"open drawer", "pick cup"}}, {"seed", 4}, {"fps", 10}});
  write_hand_episode(dir, "ep_b", 12, 7, 3, Frames::kJpg, {{"task", "pick cup"}});
  write_hand_episode(dir, "ep_c", 12, 7, 3, Frames::kVideo);
}

std::string all_problems(const DatasetReport& report) {
  std::string text;
  for (const DatasetProblem& p : report.problems) text += p.text() + "\n";
  return text;
}

TEST(DatasetCheck, CleanHandWrittenDatasetHasNoProblemAndItsSummary) {
  TempDir tmp("uvd_check_clean");
  write_clean(tmp.path);
  const DatasetReport report = check_dataset(tmp.path.string());
  EXPECT_TRUE(report.clean()) << all_problems(report);
  EXPECT_EQ(report.episodes, 3);
  EXPECT_EQ(report.frames, 36);
  EXPECT_EQ(report.action_dim, 7);
  EXPECT_EQ(report.proprio_dim, 3);
  EXPECT_EQ(report.frame_sources.at("frames/"), 2);
  EXPECT_EQ(report.frame_sources.at("video.mp4"), 1);
  EXPECT_EQ(report.with_order, 2);
  EXPECT_EQ(report.with_ground_truth, 0);
  const std::string summary = format_summary("DS", report);
  EXPECT_NE(summary.find("DS: 3 episodes, 36 frames, A = 7 action entries, P = 3 proprio"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("0 problems"), std::string::npos) << summary;
}

struct Break {
  const char* name;
  std::function<void(const fs::path& dir)> apply;
  const char* where;   // "EPISODE/FILE" the problem names
  const char* reason;  // a part of its reason
};

class DatasetCheckFinds : public ::testing::TestWithParam<Break> {};

TEST_P(DatasetCheckFinds, EachProblemOnceWithItsEpisodeAndFile) {
  const Break& b = GetParam();
  TempDir tmp(std::string("uvd_check_") + b.name);
  write_clean(tmp.path);
  b.apply(tmp.path);
  const DatasetReport report = check_dataset(tmp.path.string());
  ASSERT_EQ(report.problems.size(), 1u) << all_problems(report);
  const std::string text = report.problems[0].text();
  EXPECT_EQ(text.rfind(std::string(b.where) + ": ", 0), 0u) << text;
  EXPECT_NE(text.find(b.reason), std::string::npos) << text;
  EXPECT_NE(format_summary("DS", report).find("1 problem"), std::string::npos);
}

void remove_path(const fs::path& path) { fs::remove_all(path); }

FrameMatrix with_value(int rows, int cols, int r, int c, float value) {
  FrameMatrix m = testing::ramp(rows, cols);
  m(r, c) = value;
  return m;
}

const Break kBreaks[] = {
    {"missing_actions", [](const fs::path& d) { remove_path(d / "ep_b/actions.npy"); },
     "ep_b/actions.npy", "missing"},
    {"missing_proprio", [](const fs::path& d) { remove_path(d / "ep_a/proprio.npy"); },
     "ep_a/proprio.npy", "missing"},
    {"no_frames", [](const fs::path& d) { remove_path(d / "ep_c/video.mp4"); }, "ep_c",
     "no frames"},
    {"frame_count", [](const fs::path& d) { remove_path(d / "ep_a/frames/000011.png"); },
     "ep_a/frames/", "11 frames, but actions.npy has 12 rows"},
    {"video_frame_count",
     [](const fs::path& d) {
       write_matrix(d / "ep_c/actions.npy", testing::ramp(13, 7));
       write_matrix(d / "ep_c/proprio.npy", testing::ramp(13, 3));
     },
     "ep_c/video.mp4", "12 frames, but actions.npy has 13 rows"},
    {"proprio_rows",
     [](const fs::path& d) { write_matrix(d / "ep_b/proprio.npy", testing::ramp(11, 3)); },
     "ep_b/proprio.npy", "11 rows, but actions.npy has 12"},
    {"dtype",
     [](const fs::path& d) {
       const std::vector<std::int32_t> values(12 * 7, 1);
       testing::write_npy(d / "ep_b/actions.npy", "<i4", values.data(), 4, {12, 7});
     },
     "ep_b/actions.npy", "dtype '<i4' is not supported"},
    {"ndim",
     [](const fs::path& d) {
       const std::vector<float> values(12, 1.0f);
       testing::write_npy(d / "ep_a/proprio.npy", "<f4", values.data(), 4, {12});
     },
     "ep_a/proprio.npy", "is not 2-D"},
    {"nan",
     [](const fs::path& d) {
       write_matrix(d / "ep_c/actions.npy",
                    with_value(12, 7, 5, 2, std::numeric_limits<float>::quiet_NaN()));
     },
     "ep_c/actions.npy", "1 value(s) NaN or infinite (as float32), the first at row 5, column 2"},
    {"inf",
     [](const fs::path& d) {
       write_matrix(d / "ep_b/proprio.npy",
                    with_value(12, 3, 0, 1, std::numeric_limits<float>::infinity()));
     },
     "ep_b/proprio.npy", "NaN or infinite"},
    {"action_size",
     [](const fs::path& d) { write_matrix(d / "ep_c/actions.npy", testing::ramp(12, 6)); },
     "ep_c/actions.npy", "6 columns, but ep_a/actions.npy has 7"},
    {"proprio_size",
     [](const fs::path& d) { write_matrix(d / "ep_b/proprio.npy", testing::ramp(12, 4)); },
     "ep_b/proprio.npy", "4 columns, but ep_a/proprio.npy has 3"},
    {"unreadable_video",
     [](const fs::path& d) { std::ofstream(d / "ep_c/video.mp4") << "not a video at all"; },
     "ep_c/video.mp4", "not a video the FFmpeg backend can read"},
    {"unreadable_frame",
     [](const fs::path& d) { std::ofstream(d / "ep_b/frames/000003.jpg") << "garbage"; },
     "ep_b/frames/", "frames/000003.jpg: not a JPEG or PNG file"},
    {"meta_json", [](const fs::path& d) { std::ofstream(d / "ep_a/meta.json") << "{\"seed\": "; },
     "ep_a/meta.json", "not valid JSON"},
    {"meta_seed",
     [](const fs::path& d) { std::ofstream(d / "ep_a/meta.json") << R"({"seed": -3})"; },
     "ep_a/meta.json", "seed: expected an integer >= 0"},
    {"completion_steps",
     [](const fs::path& d) {
       std::ofstream(d / "ep_a/meta.json")
           << R"({"task_order": ["a", "b"], "completion_steps": [3]})";
     },
     "ep_a/meta.json", "completion_steps: 1 entries, but task_order has 2 subtasks"},
    {"completion_past_end",
     [](const fs::path& d) {
       std::ofstream(d / "ep_a/meta.json")
           << R"({"task_order": "a,b", "completion_steps": [3, 12]})";
     },
     "ep_a/meta.json", "completion_steps[1] is 12, past the last frame (11)"},
    {"embeddings_without_encoder",
     [](const fs::path& d) { write_matrix(d / "ep_b/embeddings.npy", testing::ramp(12, 5)); },
     "ep_b/embeddings.encoder.json", "missing"},
    {"index_missing_folder",
     [](const fs::path& d) {
       std::ofstream(d / "index.json")
           << R"([{"folder": "ep_a"}, {"folder": "ep_gone"}, {"folder": "ep_c"}])";
     },
     "ep_gone", "listed in index.json, but there is no such folder"},
    {"index_malformed",
     [](const fs::path& d) { std::ofstream(d / "index.json") << R"({"folder": "ep_a"})"; },
     "index.json", "expected a non-empty list of episodes"},
};

INSTANTIATE_TEST_SUITE_P(Kinds, DatasetCheckFinds, ::testing::ValuesIn(kBreaks),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(DatasetCheck, StoredEmbeddingsOfTwoEncodersAreOneProblem) {
  TempDir tmp("uvd_check_two_encoders");
  write_clean(tmp.path);
  for (const auto& [episode, fingerprint] :
       {std::pair{"ep_a", "1111111111111111"}, std::pair{"ep_b", "2222222222222222"}}) {
    write_matrix(tmp.path / episode / "embeddings.npy", testing::ramp(12, 5));
    std::ofstream(tmp.path / episode / "embeddings.encoder.json")
        << nlohmann::json({{"encoder", {{"name", "x"}, {"dim", 5}, {"fingerprint", fingerprint}}}});
  }
  const DatasetReport report = check_dataset(tmp.path.string());
  ASSERT_EQ(report.problems.size(), 1u) << all_problems(report);
  EXPECT_NE(report.problems[0].text().find("ep_b/embeddings.encoder.json: encoder 'x' "
                                           "(fingerprint 2222222222222222"),
            std::string::npos)
      << report.problems[0].text();
  EXPECT_EQ(report.embeddings.size(), 2u);
}

TEST(DatasetCheck, EveryProblemIsNamedNotOnlyTheFirst) {
  TempDir tmp("uvd_check_many");
  write_clean(tmp.path);
  remove_path(tmp.path / "ep_a/actions.npy");
  write_matrix(tmp.path / "ep_b/proprio.npy", testing::ramp(9, 3));
  std::ofstream(tmp.path / "ep_c/video.mp4") << "junk";
  const DatasetReport report = check_dataset(tmp.path.string());
  const std::string text = all_problems(report);
  EXPECT_EQ(report.problems.size(), 3u) << text;
  EXPECT_NE(text.find("ep_a/actions.npy: missing"), std::string::npos) << text;
  EXPECT_NE(text.find("ep_b/proprio.npy: 9 rows"), std::string::npos) << text;
  EXPECT_NE(text.find("ep_c/video.mp4:"), std::string::npos) << text;
}

TEST(DatasetCheck, EmptyFolderIsAProblemAndAMissingOneAnError) {
  TempDir tmp("uvd_check_empty");
  fs::create_directories(tmp.path / "logs");  // no episode file: not an episode
  const DatasetReport report = check_dataset(tmp.path.string());
  ASSERT_EQ(report.problems.size(), 1u) << all_problems(report);
  EXPECT_NE(report.problems[0].text().find("no episode folders"), std::string::npos);
  EXPECT_THROW(check_dataset((tmp.path / "nope").string()), std::invalid_argument);
}

}  // namespace
}  // namespace uvd::policy
