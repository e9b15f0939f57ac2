/// @file Writes the seed corpus of every fuzz target: valid inputs of each kind, small.
/// Usage: fuzz_make_corpus DIR (writes DIR/<target>/<name>; tests/fuzz/corpus in the repo).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "daemon/encode/pixel_encoder.h"
#include "daemon/io/npy.h"
#include "daemon/uvdd/config.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/paging.h"
#include "tests/fuzz/client_records.h"
#include "tests/fuzz/fuzz_inputs.h"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/following_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/goal_t.hpp"
#include "uvd/status_t.hpp"
#include "uvd/subgoals_t.hpp"
#include "uvd/task_list_t.hpp"

namespace {

namespace fs = std::filesystem;
using namespace uvd::fuzz;
using uvd::control_t;
using uvd::frame_t;
using uvd::image_data_t;

fs::path root;

void write(const std::string& target, const std::string& name,
           const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(root / target);
  std::ofstream out(root / target / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

void write_text(const std::string& target, const std::string& name, const std::string& text) {
  write(target, name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

void frame_corpus() {
  const cv::Mat image = test_image(32, 24, 3);
  const std::pair<const char*, std::int8_t> encodings[] = {{"jpeg", image_data_t::ENCODING_JPEG},
                                                           {"png", image_data_t::ENCODING_PNG},
                                                           {"rgb8", image_data_t::ENCODING_RGB8},
                                                           {"bgr8", image_data_t::ENCODING_BGR8},
                                                           {"mono8", image_data_t::ENCODING_MONO8}};
  int index = 0;
  for (const auto& [name, encoding] : encodings) {
    write("frame_message", std::string("demo_") + name,
          encoded(frame_message(kDemoStream, kDemoEpisode, index++, frame_t::ROLE_DEMO, image,
                                encoding)));
    write("frame_message", std::string("live_") + name,
          encoded(frame_message(kLiveStream, "", index++, frame_t::ROLE_LIVE, image, encoding)));
  }
  write("frame_message", "embed_only_jpeg",
        encoded(frame_message("embed", "", 0, frame_t::ROLE_EMBED_ONLY, image,
                              image_data_t::ENCODING_JPEG)));
  write("frame_message", "demo_last_index",
        encoded(frame_message(kDemoStream, kDemoEpisode, 2147483647, frame_t::ROLE_DEMO, image,
                              image_data_t::ENCODING_RGB8)));
}

// Embeddings of uvdd's encoder (the fuzz daemon's task is pixel-encoded), for a demo and a live
// stream, and one of a sender's own encoder.
void frame_embedding_corpus(uvd::encode::Encoder& encoder) {
  const uvd::Embedding e = encoder.encode_one(test_image(32, 24, 3));
  const auto message = [&](const std::string& stream, const std::string& episode, int index,
                           std::int8_t role, const std::string& fingerprint, int dim) {
    uvd::frame_embedding_t m{};
    m.stream = stream;
    m.episode = episode;
    m.frame_index = index;
    m.role = role;
    m.encoder_name = encoder.name();
    m.encoder = fingerprint;
    m.dim = dim;
    for (int k = 0; k < dim; ++k) m.values.push_back(e(k % e.size()));
    return encoded(m);
  };
  const int dim = static_cast<int>(e.size());
  write("frame_embedding_message", "demo",
        message(kDemoStream, kDemoEpisode, 0, frame_t::ROLE_DEMO, encoder.fingerprint(), dim));
  write("frame_embedding_message", "live",
        message(kLiveStream, "", 1, frame_t::ROLE_LIVE, encoder.fingerprint(), dim));
  write("frame_embedding_message", "own_encoder",
        message(kLiveStream, "", 2, frame_t::ROLE_LIVE, "lab:vit:1", 8));
}

void control_corpus() {
  const std::string stream = "fuzz";
  write("control_message", "begin_demo",
        encoded(control_message(stream, control_t::COMMAND_BEGIN_DEMO, kDemoEpisode)));
  control_t end = control_message(stream, control_t::COMMAND_END_DEMO, kDemoEpisode);
  end.num_frames = 1;
  write("control_message", "end_demo", encoded(end));
  for (std::int8_t goal = 0; goal <= 3; ++goal)
    for (std::int8_t reward = 0; reward <= 2; ++reward) {
      control_t set = control_message(stream, control_t::COMMAND_SET_TASK, "", kTaskId);
      set.goal_mode = goal;
      set.reward_mode = reward;
      write("control_message",
            "set_task_goal" + std::to_string(goal) + "_reward" + std::to_string(reward),
            encoded(set));
    }
  control_t inline_task = control_message(stream, control_t::COMMAND_SET_TASK);
  for (int k = 0; k < 2; ++k)
    inline_task.subgoal_images.push_back(
        uvd::proto::encode(test_image(24, 16, 90 * k), image_data_t::ENCODING_JPEG, 70));
  inline_task.num_subgoal_images = 2;
  write("control_message", "set_task_inline_subgoals", encoded(inline_task));
  write("control_message", "reset", encoded(control_message(stream, control_t::COMMAND_RESET)));
  write("control_message", "delete_task",
        encoded(control_message("", control_t::COMMAND_DELETE_TASK, "", kTaskId)));
  write("control_message", "list_tasks",
        encoded(control_message("", control_t::COMMAND_LIST_TASKS)));
  write("control_message", "get_task",
        encoded(control_message(stream, control_t::COMMAND_GET_TASK, "", kTaskId)));
  write("control_message", "unknown_command", encoded(control_message(stream, 9)));
}

void bot_core_corpus() {
  const cv::Mat image = test_image(32, 24, 5);
  using bot_core::image_t;
  write("bot_core_image_message", "mjpeg",
        encoded(bot_core_message(image, image_t::PIXEL_FORMAT_MJPEG)));
  write("bot_core_image_message", "rgb",
        encoded(bot_core_message(image, image_t::PIXEL_FORMAT_RGB)));
  write("bot_core_image_message", "bgr",
        encoded(bot_core_message(image, image_t::PIXEL_FORMAT_BGR)));
  write("bot_core_image_message", "gray",
        encoded(bot_core_message(image, image_t::PIXEL_FORMAT_GRAY)));
  write("bot_core_image_message", "rgb_metadata",
        encoded(bot_core_message(image, image_t::PIXEL_FORMAT_RGB, 2)));
}

// The image_decode input: encoding, preset, width, height, stride, then the bytes.
std::vector<std::uint8_t> decode_input(const image_data_t& image, std::uint8_t preset,
                                       bool declare_size) {
  auto int16 = [](int v) {
    return std::vector<std::uint8_t>{static_cast<std::uint8_t>(v & 0xff),
                                     static_cast<std::uint8_t>((v >> 8) & 0xff)};
  };
  std::vector<std::uint8_t> out{static_cast<std::uint8_t>(image.encoding), preset};
  for (int v :
       {declare_size ? image.width : 0, declare_size ? image.height : 0, image.row_stride}) {
    const auto b = int16(v);
    out.insert(out.end(), b.begin(), b.end());
  }
  out.insert(out.end(), image.data.begin(), image.data.end());
  return out;
}

void image_decode_corpus() {
  const cv::Mat image = test_image(40, 30, 7);
  const std::pair<const char*, std::int8_t> encodings[] = {{"jpeg", image_data_t::ENCODING_JPEG},
                                                           {"png", image_data_t::ENCODING_PNG},
                                                           {"rgb8", image_data_t::ENCODING_RGB8},
                                                           {"bgr8", image_data_t::ENCODING_BGR8},
                                                           {"mono8", image_data_t::ENCODING_MONO8}};
  std::uint8_t preset = 0;
  for (const auto& [name, encoding] : encodings) {
    const image_data_t data = uvd::proto::encode(image, encoding, 75);
    write("image_decode", name, decode_input(data, preset++, true));
    if (encoding == image_data_t::ENCODING_JPEG || encoding == image_data_t::ENCODING_PNG)
      write("image_decode", std::string(name) + "_undeclared", decode_input(data, preset++, false));
  }
}

void npy_corpus() {
  const fs::path dir = root / "npy_reader";
  fs::create_directories(dir);
  const float f[] = {0.5f, -1.0f, 2.0f, 3.5f, 0.0f, 1e-3f};
  const double d[] = {1.0, 2.0, -3.0, 4.25};
  const std::int32_t i[] = {0, 1, 1, 2, 5};
  uvd::io::write_npy((dir / "float32_2x3").string(), f, {2, 3});
  uvd::io::write_npy((dir / "float64_2x2").string(), d, {2, 2});
  uvd::io::write_npy((dir / "int32_5").string(), i, {5});
}

void config_corpus() {
  write_text("config_parser", "default", uvd::uvdd::format_config(uvd::uvdd::default_config()));
  write_text("config_parser", "small",
             "workers = 2\nbot-core = [\"CAM=cam\", \"CAM2=cam2\"]\nlog-level = \"warn\"\n"
             "gamma = 0.08\nnormalize = true\nprefix = \"A_\\u00e9\\t\"\n");
  write_text("config_parser", "bad_value", "workers = 0\n");
}

void task_corpus(uvd::encode::Encoder& encoder) {
  write("task_file", "pixel_task", encoded(test_task(encoder, kTaskId, 3)));
  uvd::task_t small = test_task(encoder, "small", 4);
  small.dim = 2;
  for (auto& row : small.embeddings) row.resize(2);
  small.num_missing = 1;
  small.missing_frames = {7};
  write("task_file", "small_task", encoded(small));
}

// uvdd's outputs as a client receives them (client_records.h): a final list in pages (in order,
// out of order, with a repeat and with one missing), a task list in pages, a heartbeat, a goal,
// an error, a following_t and an embedding of stream cam0, episode fuzz_task.
void client_outputs_corpus() {
  using uvd::fuzz::Output;
  using uvd::fuzz::Record;
  const std::string stream = "cam0", episode = "fuzz_task";
  uvd::subgoals_t list{};
  list.stream = stream;
  list.episode = episode;
  list.is_final = true;
  list.stored = true;
  list.encoder = "pixel";
  list.num_frames = 30;
  list.dim = 4;
  list.min_interval = 5;
  list.gamma = 0.08;
  for (int k = 0; k < 3; ++k) {
    list.subgoals.push_back(10 * k + 9);
    list.subgoal_frames.push_back(10 * k + 9);
    list.budgets.push_back(10);
    list.embeddings.push_back({0.1f * k, 0.2f, 0.3f, 0.4f});
    list.thumbnails.push_back(
        uvd::proto::encode(test_image(16, 12, k), image_data_t::ENCODING_JPEG));
  }
  list.num_subgoals = 3;
  list.missing_frames = {4};
  list.num_missing = 1;
  // max_bytes 1: one subgoal (or missing frame) per page.
  std::vector<Record> pages;
  for (const auto& page : uvd::proto::split_pages(list, 1))
    pages.push_back({Output::kSubgoals, encoded(page)});
  write("client_outputs", "final_list_one_page",
        uvd::fuzz::format_records(
            {{Output::kSubgoals, encoded(uvd::proto::split_pages(list, 1 << 20).front())}}));
  write("client_outputs", "final_list_pages", uvd::fuzz::format_records(pages));
  std::vector<Record> shuffled = {pages[3], pages[1], pages[1], pages[0], pages[2]};
  write("client_outputs", "final_list_pages_shuffled", uvd::fuzz::format_records(shuffled));
  write("client_outputs", "final_list_page_missing",
        uvd::fuzz::format_records({pages[0], pages[2], pages[3]}));
  uvd::subgoals_t provisional = list;
  provisional.is_final = false;
  provisional.stored = false;
  provisional.utime = 123;
  std::vector<Record> provisional_pages;
  for (const auto& page : uvd::proto::split_pages(provisional, 1))
    provisional_pages.push_back({Output::kSubgoals, encoded(page)});
  write("client_outputs", "provisional_list_pages", uvd::fuzz::format_records(provisional_pages));

  uvd::task_list_t tasks{};
  tasks.utime = 77;
  for (int k = 0; k < 3; ++k) {
    uvd::task_info_t t{};
    t.id = "task" + std::to_string(k);
    t.encoder = "pixel";
    t.dim = 4;
    t.num_frames = 30;
    t.subgoals = {9, 19};
    t.budgets = {10, 10};
    t.num_subgoals = 2;
    tasks.tasks.push_back(t);
  }
  tasks.num_tasks = 3;
  std::vector<Record> task_pages;
  for (const auto& page : uvd::proto::split_pages(tasks, 1))
    task_pages.push_back({Output::kTasks, encoded(page)});
  write("client_outputs", "task_list_pages", uvd::fuzz::format_records(task_pages));

  uvd::status_t status{};
  status.daemon_id = "host:1";
  status.shard_count = 1;
  status.encoder = "pixel";
  status.dim = 4;
  status.workers = 2;
  uvd::stream_status_t st{};
  st.stream = stream;
  st.episode = "r";
  st.task_id = episode;
  st.goal_index = 1;
  st.num_goals = 3;
  status.streams = {st};
  status.num_streams = 1;
  uvd::goal_t goal{};
  goal.stream = stream;
  goal.episode = episode;
  goal.task_id = episode;
  goal.num_goals = 3;
  goal.next_goal_index = 1;
  uvd::error_t error{};
  error.stream = stream;
  error.episode = episode;
  error.frame_index = -1;
  error.code = "unknown_task";
  error.text = "task_id: no such task";
  uvd::following_t following{};
  following.stream = stream;
  following.task_id = episode;
  following.num_goals = 3;
  uvd::embedding_t embedding{};
  embedding.stream = stream;
  embedding.episode = episode;
  embedding.encoder = "pixel";
  embedding.dim = 4;
  embedding.values = {1, 2, 3, 4};
  write("client_outputs", "status",
        uvd::fuzz::format_records({{Output::kStatus, encoded(status)}}));
  write("client_outputs", "goal", uvd::fuzz::format_records({{Output::kGoal, encoded(goal)}}));
  write("client_outputs", "error", uvd::fuzz::format_records({{Output::kError, encoded(error)}}));
  write("client_outputs", "following",
        uvd::fuzz::format_records({{Output::kFollowing, encoded(following)}}));
  write("client_outputs", "embedding",
        uvd::fuzz::format_records({{Output::kEmbedding, encoded(embedding)}}));
  std::vector<Record> everything = pages;
  everything.insert(everything.end(), task_pages.begin(), task_pages.end());
  everything.push_back({Output::kStatus, encoded(status)});
  everything.push_back({Output::kGoal, encoded(goal)});
  everything.push_back({Output::kError, encoded(error)});
  everything.push_back({Output::kFollowing, encoded(following)});
  everything.push_back({Output::kEmbedding, encoded(embedding)});
  write("client_outputs", "everything", uvd::fuzz::format_records(everything));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_corpus DIR\n";
    return 2;
  }
  root = argv[1];
  uvd::encode::PixelEncoder encoder;
  frame_corpus();
  frame_embedding_corpus(encoder);
  control_corpus();
  bot_core_corpus();
  image_decode_corpus();
  npy_corpus();
  config_corpus();
  task_corpus(encoder);
  client_outputs_corpus();
  std::cout << "corpus written to " << root.string() << "\n";
  return 0;
}
