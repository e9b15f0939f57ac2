/// @file `uvd batch`: the real binary on a generated dataset (videos, a uvd-sim style frames
/// folder, a corrupt video): manifest, sharded runs equal to one unsharded run byte for byte,
/// resuming, failures recorded, summary and its refusals.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>

#include "tests/cli/run_uvd.h"
#include "tests/fixtures/test_media.h"

namespace uvd {
namespace {

namespace fs = std::filesystem;

using uvd::testing::Result;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

nlohmann::json json_file(const fs::path& path) { return nlohmann::json::parse(slurp(path)); }

class BatchCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = fs::temp_directory_path() / ("uvd_batch_data_" + std::to_string(::getpid()));
    fs::remove_all(data_);
    // Three videos of different lengths, one of them nested; a uvd-sim episode with frames/.
    fs::create_directories(data_ / "kitchen" / "ep_7" / "frames");
    ASSERT_TRUE(encode::testing::write_scene_video((data_ / "a.avi").string(), 12, 96, 64, 10));
    ASSERT_TRUE(encode::testing::write_scene_video((data_ / "b.avi").string(), 8, 96, 64, 10));
    ASSERT_TRUE(
        encode::testing::write_scene_video((data_ / "kitchen" / "c.avi").string(), 10, 96, 64, 10));
    for (int t = 0; t < 24; ++t) {
      cv::Mat bgr;
      cv::cvtColor(encode::testing::scene_frame(t, 8, 96, 64), bgr, cv::COLOR_RGB2BGR);
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", t);
      cv::imwrite((data_ / "kitchen" / "ep_7" / "frames" / name).string(), bgr);
    }
    std::ofstream(data_ / "broken.mp4") << "not a video at all";
  }
  static void TearDownTestSuite() { fs::remove_all(data_); }

  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uvd_batch_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  Result uvd(const std::string& args) const {
    return uvd::testing::run_uvd(args, path("stderr.txt"));
  }

  // Writes the manifest of the dataset and returns its path.
  std::string manifest() const {
    const std::string m = path("manifest.tsv");
    const Result r = uvd("batch manifest " + data_.string() + " --out " + m);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return m;
  }

  static fs::path data_;
  fs::path dir_;
};
fs::path BatchCommandTest::data_;

// The record without what depends on when and where it ran.
nlohmann::json stable(nlohmann::json record) {
  record.erase("timing_s");
  record.erase("shard");
  return record;
}

TEST_F(BatchCommandTest, ManifestListsVideosAndFramesFoldersWithTheirIds) {
  const std::string text = slurp(manifest());
  std::set<std::string> ids;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') ids.insert(line.substr(line.find('\t') + 1));
  EXPECT_EQ(ids, (std::set<std::string>{"a", "b", "broken", "kitchen__c", "kitchen__ep_7"}))
      << text;
}

TEST_F(BatchCommandTest, ShardsTogetherEqualOneRunByteForByte) {
  const std::string m = manifest();
  const Result whole = uvd("batch run --quiet --manifest " + m + " --out " + path("whole"));
  // Issue 22: a failed episode exited 0 (Slurm showed success), and FFmpeg's own "moov atom not
  // found" reached the terminal.
  EXPECT_EQ(whole.exit_code, 3) << whole.err;
  EXPECT_NE(whole.out.find("5 episodes (4 processed, 0 already done, 1 failed)"), std::string::npos)
      << whole.out;
  EXPECT_NE(whole.err.find("uvd: error: 1 of 5 episodes of shard 0/1 failed (the first: broken: "),
            std::string::npos)
      << whole.err;
  EXPECT_NE(whole.err.find((data_ / "broken.mp4").string() +
                           ": not a video the FFmpeg backend can read)"),
            std::string::npos)
      << whole.err;
  EXPECT_EQ(whole.err.find("moov atom"), std::string::npos) << whole.err;
  // Shard 0 of 2 holds the manifest's episodes 0, 2 and 4: "broken" is episode 2.
  for (const auto& [shard, code] : {std::pair{"0/2", 3}, std::pair{"1/2", 0}}) {
    const Result r = uvd("batch run --quiet --manifest " + m + " --out " + path("sharded") +
                         " --shard " + shard);
    ASSERT_EQ(r.exit_code, code) << shard << ": " << r.err;
  }
  int compared = 0;
  for (const auto& episode : fs::directory_iterator(fs::path(path("whole")) / "episodes")) {
    const fs::path twin = fs::path(path("sharded")) / "episodes" / episode.path().filename();
    for (const auto& file : fs::recursive_directory_iterator(episode.path())) {
      if (!file.is_regular_file()) continue;
      const fs::path other = twin / file.path().lexically_relative(episode.path());
      ASSERT_TRUE(fs::exists(other)) << other;
      if (file.path().filename() == "record.json") {
        EXPECT_EQ(stable(json_file(file.path())), stable(json_file(other))) << other;
      } else {
        EXPECT_EQ(slurp(file.path()), slurp(other)) << other;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 4 * 4);  // embeddings.npy, .encoder.json, labels.npy, decomposition.json
  const nlohmann::json failed =
      json_file(fs::path(path("sharded")) / "episodes" / "broken" / "record.json");
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_NE(failed["reason"].get<std::string>().find("broken.mp4"), std::string::npos) << failed;
  const nlohmann::json ep7 =
      json_file(fs::path(path("sharded")) / "episodes" / "kitchen__ep_7" / "decomposition.json");
  EXPECT_EQ(ep7["num_frames"], 24);
  // The same subgoals as `uvd decompose` on that folder.
  const Result one = uvd("decompose --quiet --json - --frames " +
                         (data_ / "kitchen" / "ep_7" / "frames").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(ep7["subgoals"], nlohmann::json::parse(one.out)["subgoals"]);
  EXPECT_EQ(ep7["budgets"], nlohmann::json::parse(one.out)["budgets"]);
}

TEST_F(BatchCommandTest, ARerunSkipsFinishedEpisodesAndRedoesTheUnfinished) {
  const std::string m = manifest();
  const std::string out = path("out");
  ASSERT_EQ(uvd("batch run --quiet --manifest " + m + " --out " + out).exit_code, 3);
  const fs::path labels = fs::path(out) / "episodes" / "a" / "labels.npy";
  const auto written = fs::last_write_time(labels);
  // A run stopped while it worked on b: b's folder is not there, a temporary one is.
  fs::remove_all(fs::path(out) / "episodes" / "b");
  fs::create_directories(fs::path(out) / "episodes" / ".partial-b-1");
  const Result again = uvd("batch run --quiet --manifest " + m + " --out " + out);
  ASSERT_EQ(again.exit_code, 3) << again.err;  // broken fails again
  EXPECT_NE(again.out.find("(1 processed, 3 already done, 1 failed)"), std::string::npos)
      << again.out;  // b, and broken once more
  EXPECT_EQ(fs::last_write_time(labels), written);
  EXPECT_TRUE(fs::exists(fs::path(out) / "episodes" / "b" / "labels.npy"));

  // Other parameters into the same folder are refused, naming the episode.
  const Result other =
      uvd("batch run --quiet --manifest " + m + " --out " + out + " --min-interval 3");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("another encoder or other parameters"), std::string::npos) << other.err;
}

TEST_F(BatchCommandTest, SummaryIndexesEveryEpisodeAndRefusesMixedOutputs) {
  const std::string m = manifest();
  const std::string out = path("out");
  ASSERT_EQ(uvd("batch run --quiet --manifest " + m + " --out " + out + " --shard 1/2").exit_code,
            0);
  Result s = uvd("batch summary --out " + out + " --manifest " + m);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  nlohmann::json index = json_file(fs::path(out) / "index.json");
  // Shard 1 of 2 holds the manifest's episodes 1 and 3: "b" and "kitchen__c".
  EXPECT_EQ(index["ok"], 2);
  EXPECT_EQ(index["missing"], nlohmann::json({"a", "broken", "kitchen__ep_7"}));
  ASSERT_EQ(uvd("batch run --quiet --manifest " + m + " --out " + out + " --shard 0/2").exit_code,
            3);  // broken
  s = uvd("batch summary --out " + out + " --manifest " + m);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  index = json_file(fs::path(out) / "index.json");
  EXPECT_EQ(index["ok"], 4);
  EXPECT_EQ(index["failed"], 1);
  EXPECT_TRUE(index["missing"].empty());
  EXPECT_EQ(index["shards"].size(), 2u);
  const std::string csv = slurp(fs::path(out) / "index.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;

  // An episode of another configuration copied in: the summary refuses to merge.
  const std::string other = path("other");
  ASSERT_EQ(
      uvd("batch run --quiet --manifest " + m + " --out " + other + " --min-interval 3").exit_code,
      3);  // broken
  fs::remove_all(fs::path(out) / "episodes" / "a");
  fs::copy(fs::path(other) / "episodes" / "a", fs::path(out) / "episodes" / "a");
  s = uvd("batch summary --out " + out);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("are not merged"), std::string::npos) << s.err;
}

TEST_F(BatchCommandTest, BadManifestsAndShardsAreNamed) {
  std::ofstream(path("bad.tsv")) << "# comment\nx.avi\tok-id\nonly-one-field\n";
  Result r = uvd("batch run --manifest " + path("bad.tsv") + " --out " + path("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 3: expected SOURCE<TAB>ID[<TAB>FPS]"), std::string::npos) << r.err;
  std::ofstream(path("dup.tsv")) << "x.avi\tsame\ny.avi\tsame\n";
  r = uvd("batch run --manifest " + path("dup.tsv") + " --out " + path("o"));
  EXPECT_NE(r.err.find("line 2: ID 'same' appears twice"), std::string::npos) << r.err;
  std::ofstream(path("id.tsv")) << "x.avi\t../escape\n";
  r = uvd("batch run --manifest " + path("id.tsv") + " --out " + path("o"));
  EXPECT_NE(r.err.find("line 1: ID '../escape'"), std::string::npos) << r.err;
  r = uvd("batch run --manifest " + manifest() + " --out " + path("o") + " --shard 2/2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard: '2/2': I = 2 is not in 0 .. 1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace uvd
