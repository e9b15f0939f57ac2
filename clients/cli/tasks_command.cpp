/// @file `uvd tasks list|show ID|delete ID`: the task library of a running uvdd.

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/lib/uvd_client.h"

namespace uvd::cli {
namespace {

struct TasksOptions {
  std::string id;
  bool json = false;
  BusOptions bus;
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

uvd::task_list_t fetch(client::Client& client, const BusOptions& bus) {
  client.request_tasks();
  try {
    return client.wait_tasks(timeout_of(bus));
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
    std::cout << json.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("{:<32} {:>7} {:>9} {:<17} {}\n", "ID", "FRAMES", "SUBGOALS", "ENCODER",
                           "CREATED");
  for (const auto& t : list.tasks)
    std::cout << fmt::format("{:<32} {:>7} {:>9} {:<17} {}\n", t.id, t.num_frames, t.num_subgoals,
                             t.encoder, iso_time(t.created_utime));
  std::cout << list.num_tasks << " task(s)\n";
}

void show_task(const TasksOptions& o) {
  auto client = connect(o.bus);
  const uvd::task_info_t t = find(fetch(*client, o.bus), o.id);
  const nlohmann::json json = task_json(t);
  if (o.json) {
    std::cout << json.dump(2) << "\n";
    return;
  }
  std::cout << "id:        " << t.id << "\nencoder:   " << t.encoder << " (dim " << t.dim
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

}  // namespace

void add_tasks_command(CLI::App& app) {
  auto o = std::make_shared<TasksOptions>();
  CLI::App* command = app.add_subcommand("tasks", "The task library of a running uvdd");
  command->require_subcommand(1);
  CLI::App* list = command->add_subcommand("list", "List every task");
  CLI::App* show = command->add_subcommand("show", "Show one task");
  CLI::App* remove = command->add_subcommand("delete", "Delete one task");
  show->add_option("ID", o->id, "Task id")->required();
  remove->add_option("ID", o->id, "Task id")->required();
  for (CLI::App* sub : {list, show, remove}) {
    sub->add_flag("--json", o->json, "Print JSON");
    add_bus_options(sub, o->bus);
  }
  list->callback([o] { list_tasks(*o); });
  show->callback([o] { show_task(*o); });
  remove->callback([o] { delete_task(*o); });
}

}  // namespace uvd::cli
