/// @file `uvd tasks list|show ID|delete ID`: the task library of a running uvdd; `uvd tasks
/// export ID --out DIR`: a stored task's files as NumPy, JSON and PNG.

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/lib/uvd_client.h"
#include "daemon/io/npy.h"
#include "proto_lcm/ids.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/task_file.h"

namespace uvd::cli {
namespace {

namespace fs = std::filesystem;

struct TasksOptions {
  std::string id;
  bool json = false;
  BusOptions bus;
  std::string data_dir = proto::default_data_dir();
  std::string out_dir;
};

std::string iso_time(std::int64_t utime) {
  const std::time_t seconds = static_cast<std::time_t>(utime / 1000000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

nlohmann::json task_json(const uvd::task_info_t& t) {
  return {{"id", t.id},
          {"encoder", t.encoder},
          {"dim", t.dim},
          {"num_frames", t.num_frames},
          {"created", iso_time(t.created_utime)},
          {"subgoals", t.subgoals},
          {"budgets", t.budgets}};
}

// JSON text of what came over the bus: uvdd validates its task files, but a string that is
// not UTF-8 (another publisher, an older uvdd) is printed with U+FFFD, never an exception that
// loses the whole list.
std::string dump(const nlohmann::json& json) {
  return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

uvd::task_list_t fetch(client::Client& client, const BusOptions& bus) {
  try {
    return client.fetch_tasks(timeout_of(bus), resend_every_of(bus));
  } catch (const client::ClientError& e) {
    throw InputError(e.what());
  }
}

uvd::task_info_t find(const uvd::task_list_t& list, const std::string& id) {
  for (const auto& t : list.tasks)
    if (t.id == id) return t;
  throw InputError("task '" + id + "': not in uvdd's library");
}

void list_tasks(const TasksOptions& o) {
  auto client = connect(o.bus);
  const uvd::task_list_t list = fetch(*client, o.bus);
  if (o.json) {
    nlohmann::json json = nlohmann::json::array();
    for (const auto& t : list.tasks) json.push_back(task_json(t));
    std::cout << dump(json) << "\n";
    return;
  }
  std::cout << fmt::format("{:<32} {:>7} {:>9} {:<17} {}\n", "ID", "FRAMES", "SUBGOALS", "ENCODER",
                           "CREATED");
  for (const auto& t : list.tasks)
    std::cout << fmt::format("{:<32} {:>7} {:>9} {:<17} {}\n", proto::escape_unprintable(t.id),
                             t.num_frames, t.num_subgoals, proto::escape_unprintable(t.encoder),
                             iso_time(t.created_utime));
  std::cout << list.num_tasks << " task(s)\n";
}

void show_task(const TasksOptions& o) {
  auto client = connect(o.bus);
  const uvd::task_info_t t = find(fetch(*client, o.bus), o.id);
  const nlohmann::json json = task_json(t);
  if (o.json) {
    std::cout << dump(json) << "\n";
    return;
  }
  std::cout << "id:        " << proto::escape_unprintable(t.id)
            << "\nencoder:   " << proto::escape_unprintable(t.encoder) << " (dim " << t.dim
            << ")\nframes:    " << t.num_frames << "\ncreated:   " << iso_time(t.created_utime)
            << "\nsubgoals:  " << json["subgoals"].dump()
            << "\nbudgets:   " << json["budgets"].dump() << "\n";
}

void delete_task(const TasksOptions& o) {
  auto client = connect(o.bus);
  std::optional<uvd::error_t> refused;
  client->on_error([&](const uvd::error_t& e) {
    if (e.frame_index < 0 && e.stream.empty() && e.channel == client->channels().control)
      refused = e;
  });
  std::optional<uvd::task_list_t> after;
  client->on_tasks([&](const uvd::task_list_t& l) { after = l; });
  client->delete_task(o.id);
  const auto deadline = std::chrono::steady_clock::now() + timeout_of(o.bus);
  while (!after && !refused && std::chrono::steady_clock::now() < deadline) client->handle(50);
  if (refused) throw InputError("delete '" + o.id + "': " + refused->code + ": " + refused->text);
  if (!after) throw InputError("delete '" + o.id + "': no answer from uvdd (is it running?)");
  if (o.json) {
    std::cout << nlohmann::json({{"deleted", o.id}}).dump() << "\n";
  } else {
    std::cout << "deleted task '" << o.id << "'\n";
  }
}

// The stored task's file, read directly: all of it (every frame's embedding and label) is
// more than the bus carries on request, and it works while uvdd is stopped.
uvd::task_t read_stored_task(const TasksOptions& o) {
  if (auto problem = proto::task_id_problem(o.id)) throw InputError("ID: " + *problem);
  const fs::path file =
      fs::path(o.data_dir) / proto::kTasksSubdir / (o.id + proto::kTaskFileExtension);
  if (!fs::exists(file))
    throw InputError(fmt::format("task '{}': no {} (is --data-dir {} uvdd's?)", o.id, file.string(),
                                 o.data_dir));
  try {
    return proto::read_task_file(file.string());
  } catch (const proto::TaskFileError& e) {
    throw InputError(e.what());
  }
}

// The thumbnails of a task file, decoded (RGB; empty where the demo was sent as embeddings).
// A thumbnail beyond kMaxThumbnailPixels (uvdd writes at most 1024 pixels a side) is refused
// naming the file, before anything is written: a 36 Mpx "thumbnail" took 16 s and 299 MB.
std::vector<cv::Mat> decode_thumbnails(const TasksOptions& o, const uvd::task_t& t) {
  proto::DecodeLimits limits;
  limits.max_pixels = proto::kMaxThumbnailPixels;
  std::vector<cv::Mat> images;
  for (int k = 0; k < t.num_subgoals; ++k) {
    if (t.thumbnails[k].size == 0) {
      images.emplace_back();
      continue;
    }
    try {
      images.push_back(proto::decode(t.thumbnails[k], limits));
    } catch (const std::exception& e) {
      throw InputError(
          fmt::format("task '{}': thumbnails[{}]: {} (a thumbnail is at most {} "
                      "pixels; is the task file uvdd's?)",
                      o.id, k, e.what(), proto::kMaxThumbnailPixels));
    }
  }
  return images;
}

void export_task(const TasksOptions& o) {
  const uvd::task_t t = read_stored_task(o);
  const std::vector<cv::Mat> images = decode_thumbnails(o, t);
  const fs::path out(o.out_dir);
  fs::create_directories(out / "thumbnails");
  std::vector<float> rows;
  rows.reserve(static_cast<std::size_t>(t.num_frames) * static_cast<std::size_t>(t.dim));
  for (const auto& row : t.embeddings) rows.insert(rows.end(), row.begin(), row.end());
  const std::size_t frames = static_cast<std::size_t>(t.num_frames);
  io::write_npy((out / "embeddings.npy").string(), rows.data(),
                {frames, static_cast<std::size_t>(t.dim)});
  io::write_npy((out / "labels.npy").string(), t.labels.data(), {frames});
  io::write_npy((out / "frame_indices.npy").string(), t.frame_indices.data(), {frames});

  nlohmann::json thumbnails = nlohmann::json::array();
  for (int k = 0; k < t.num_subgoals; ++k) {
    if (t.thumbnails[k].size == 0) {  // the demo was sent as embeddings: no images
      thumbnails.push_back(nullptr);
      continue;
    }
    const std::string name = fmt::format("thumbnails/subgoal_{:03d}.png", k);
    cv::Mat bgr;
    cv::cvtColor(images[k], bgr, cv::COLOR_RGB2BGR);
    if (!cv::imwrite((out / name).string(), bgr))
      throw InputError("--out: cannot write " + (out / name).string());
    thumbnails.push_back(name);
  }
  std::vector<int> subgoal_frames;
  for (const int row : t.subgoals) subgoal_frames.push_back(t.frame_indices[row]);
  const nlohmann::json json = {
      {"id", t.id},
      {"encoder", t.encoder},
      {"dim", t.dim},
      {"num_frames", t.num_frames},
      {"created", iso_time(t.created_utime)},
      {"params",
       {{"min_interval", t.min_interval},
        {"gamma", t.gamma},
        {"window", t.window == 0 ? nlohmann::json(nullptr) : nlohmann::json(t.window)},
        {"normalize", t.normalize != 0}}},  // an int8 on the wire, a boolean in JSON
      {"subgoals", t.subgoals},
      {"subgoal_frames", subgoal_frames},
      {"budgets", t.budgets},
      {"missing_frames", t.missing_frames},
      {"thumbnails", thumbnails},
      {"files",
       {{"embeddings", "embeddings.npy"},
        {"labels", "labels.npy"},
        {"frame_indices", "frame_indices.npy"}}}};
  std::ofstream(out / "task.json") << json.dump(2) << "\n";
  if (o.json) {
    std::cout << nlohmann::json({{"exported", t.id}, {"out", out.string()}}).dump() << "\n";
  } else {
    std::cout << fmt::format(
        "exported task '{}' to {}: embeddings.npy ({} x {}), labels.npy, "
        "frame_indices.npy, task.json, {} thumbnail(s)\n",
        t.id, out.string(), t.num_frames, t.dim, t.num_subgoals);
  }
}

}  // namespace

void add_tasks_command(CLI::App& app) {
  auto o = std::make_shared<TasksOptions>();
  CLI::App* command = app.add_subcommand("tasks", "The task library of a running uvdd");
  command->require_subcommand(1);
  CLI::App* list = command->add_subcommand("list", "List every task");
  CLI::App* show = command->add_subcommand("show", "Show one task");
  CLI::App* remove = command->add_subcommand("delete", "Delete one task");
  CLI::App* exporter = command->add_subcommand(
      "export",
      "Write a stored task as files: embeddings.npy (every frame, float32), labels.npy and "
      "frame_indices.npy (int32), task.json (subgoals, budgets, encoder, parameters) and "
      "thumbnails/*.png; reads the task file, uvdd need not run");
  show->add_option("ID", o->id, "Task id")->required();
  remove->add_option("ID", o->id, "Task id")->required();
  exporter->add_option("ID", o->id, "Task id")->required();
  exporter->add_option("--out", o->out_dir, "Output directory (created)")->required();
  exporter->add_option("--data-dir", o->data_dir, "uvdd's --data-dir")->capture_default_str();
  exporter->add_flag("--json", o->json, "Print JSON");
  for (CLI::App* sub : {list, show, remove}) {
    sub->add_flag("--json", o->json, "Print JSON");
    add_bus_options(sub, o->bus);
  }
  list->callback([o] { list_tasks(*o); });
  show->callback([o] { show_task(*o); });
  remove->callback([o] { delete_task(*o); });
  exporter->callback([o] { export_task(*o); });
}

}  // namespace uvd::cli
