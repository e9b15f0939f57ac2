/// @file `uvd follow`, `uvd reset` and `uvd demo begin|end`: point an existing camera (a
/// bot_core.image_t channel mapped with uvdd --bot-core, or any stream) at a task, restart it,
/// or record a demo on it, from the command line.

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/lib/uvd_client.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/modes.h"

namespace uvd::cli {
namespace {

struct ControlOptions {
  std::string stream;
  std::string id;  // task or demo episode
  std::string goal_mode = proto::kDefaultModeName;
  std::string reward_mode = proto::kDefaultModeName;
  bool json = false;
  BusOptions bus;
};

// Refusals of a command for a stream (frame_index -1) that end the command.
const std::set<proto::ErrorCode> kRefusals = {
    proto::ErrorCode::kUnknownTask,    proto::ErrorCode::kBadTaskId,
    proto::ErrorCode::kBadField,       proto::ErrorCode::kBadStream,
    proto::ErrorCode::kTooManyStreams, proto::ErrorCode::kStreamNotAllowed,
    proto::ErrorCode::kTaskExists,     proto::ErrorCode::kDemoActive,
    proto::ErrorCode::kRateLimited};

// Pumps until `done` is true for a heartbeat, or a refusal for the stream arrives (thrown as
// InputError), or --timeout passes (InputError).
void await_status(client::Client& client, const ControlOptions& o, const std::string& what,
                  const std::function<bool(const uvd::status_t&)>& done) {
  std::optional<uvd::error_t> refused;
  bool confirmed = false;
  client.on_error([&](const uvd::error_t& e) {
    const auto code = proto::error_code_from_wire(e.code);
    if (e.stream == o.stream && e.frame_index < 0 && code && kRefusals.count(*code) != 0)
      refused = e;
  });
  client.on_status([&](const uvd::status_t& s) { confirmed = confirmed || done(s); });
  const auto deadline = std::chrono::steady_clock::now() + timeout_of(o.bus);
  while (!confirmed && !refused && std::chrono::steady_clock::now() < deadline) client.handle(50);
  if (refused)
    throw InputError(what + ": uvdd refused it: " + refused->code + ": " + refused->text);
  if (!confirmed)
    throw InputError(
        fmt::format("{}: no confirmation from uvdd within {} s (is it running with "
                    "--prefix {} on this LCM URL?)",
                    what, o.bus.timeout_s, o.bus.client.prefix));
}

const uvd::stream_status_t* find_stream(const uvd::status_t& s, const std::string& stream) {
  for (const auto& st : s.streams)
    if (st.stream == stream) return &st;
  return nullptr;
}

void follow(const ControlOptions& o) {
  auto client = connect(o.bus);
  // Confirmed by uvdd (following_t) or refused with its error.
  try {
    client->follow_task(
        o.stream, o.id, static_cast<client::GoalMode>(proto::goal_mode_from_name(o.goal_mode)),
        static_cast<client::RewardMode>(proto::reward_mode_from_name(o.reward_mode)),
        timeout_of(o.bus), resend_every_of(o.bus));
  } catch (const client::ClientError& e) {
    const std::string what = "follow '" + o.id + "'";
    if (e.error)
      throw InputError(what + ": uvdd refused it: " + e.error->code + ": " + e.error->text);
    throw InputError(fmt::format(
        "{}: no confirmation from uvdd within {} s (is it running with --prefix {} on this LCM "
        "URL?)",
        what, o.bus.timeout_s, o.bus.client.prefix));
  }
  std::cout << "stream '" << o.stream << "' follows task '" << o.id << "'\n";
}

void reset(const ControlOptions& o) {
  auto client = connect(o.bus);
  client->reset(o.stream);
  await_status(*client, o, "reset '" + o.stream + "'",
               [&](const uvd::status_t& s) { return find_stream(s, o.stream) != nullptr; });
  std::cout << "stream '" << o.stream << "' reset: the relay starts over at the first subgoal\n";
}

void demo_begin(const ControlOptions& o) {
  auto client = connect(o.bus);
  client->begin_demo(o.stream, o.id);
  // BEGIN_DEMO is not answered either: a refusal comes at once, so a heartbeat that lists the
  // stream with none before it means the demo is being recorded.
  await_status(*client, o, "demo '" + o.id + "'",
               [&](const uvd::status_t& s) { return find_stream(s, o.stream) != nullptr; });
  std::cout << "recording demo '" << o.id << "' on stream '" << o.stream
            << "'; end it with: uvd demo end " << o.stream << " " << o.id << "\n";
}

void demo_end(const ControlOptions& o) {
  auto client = connect(o.bus);
  uvd::subgoals_t s;
  try {
    // -1: uvdd knows how many frames a bot_core camera sent during the demo.
    s = client->finish_demo(o.stream, o.id, -1, timeout_of(o.bus));
  } catch (const client::ClientError& e) {
    throw InputError("demo '" + o.id + "': " + e.what());
  }
  if (o.json) {
    std::cout << nlohmann::json({{"task_id", s.episode},
                                 {"stream", s.stream},
                                 {"stored", s.stored != 0},
                                 {"num_frames", s.num_frames},
                                 {"subgoals", s.subgoals},
                                 {"subgoal_frames", s.subgoal_frames},
                                 {"budgets", s.budgets},
                                 {"missing_frames", s.missing_frames},
                                 {"encoder", s.encoder}})
                     .dump(2)
              << "\n";
  } else {
    std::cout << fmt::format("demo '{}': {} frames, {} subgoals, {} missing, {}\n", s.episode,
                             s.num_frames, s.num_subgoals, s.num_missing,
                             s.stored ? "stored" : "NOT stored");
  }
  if (!s.stored) throw InputError("demo '" + o.id + "': uvdd did not store it (see its errors)");
}

}  // namespace

void add_control_commands(CLI::App& app) {
  auto o = std::make_shared<ControlOptions>();
  CLI::App* follow_cmd =
      app.add_subcommand("follow", "Make a stream (e.g. a bot_core camera) follow a stored task");
  follow_cmd->add_option("STREAM", o->stream, "Stream id")->required();
  follow_cmd->add_option("TASK", o->id, "Stored task id")->required();
  add_mode_options(follow_cmd, o->goal_mode, o->reward_mode);
  add_bus_options(follow_cmd, o->bus);
  follow_cmd->callback([o] { follow(*o); });

  CLI::App* reset_cmd = app.add_subcommand(
      "reset", "Restart a stream's goal relay and rewards (and discard a demo it records)");
  reset_cmd->add_option("STREAM", o->stream, "Stream id")->required();
  add_bus_options(reset_cmd, o->bus);
  reset_cmd->callback([o] { reset(*o); });

  CLI::App* demo_cmd = app.add_subcommand(
      "demo", "Record a demo on a stream whose frames come from elsewhere (a bot_core camera)");
  demo_cmd->require_subcommand(1);
  CLI::App* begin = demo_cmd->add_subcommand("begin", "Start recording: BEGIN_DEMO");
  CLI::App* end = demo_cmd->add_subcommand(
      "end", "Stop recording (END_DEMO) and print the final subgoals; exit 2 if not stored");
  for (CLI::App* sub : {begin, end}) {
    sub->add_option("STREAM", o->stream, "Stream id")->required();
    sub->add_option("ID", o->id, "Demo episode id: it becomes the task id")->required();
    add_bus_options(sub, o->bus);
  }
  end->add_flag("--json", o->json, "Print the final list as JSON");
  begin->callback([o] { demo_begin(*o); });
  end->callback([o] { demo_end(*o); });
}

}  // namespace uvd::cli
