/// @file `uvd monitor`: a live terminal view of every uvdd on the bus (one heartbeat each per
/// second) and its streams, refreshed in place; a daemon gone silent is shown with the
/// streams it leaves unserved.

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "clients/cli/bus_options.h"
#include "clients/cli/commands.h"
#include "clients/lib/uvd_client.h"
#include "proto_lcm/modes.h"

namespace uvd::cli {
namespace {

struct MonitorOptions {
  int count = 0;  // heartbeats to show, 0 = until interrupted
  BusOptions bus;
};

using Clock = std::chrono::steady_clock;

// Heartbeats come at 1 Hz: a daemon missing three is taken for gone.
constexpr double kSilentAfterSeconds = 3.0;

// What a daemon serves: "every stream", or its shard and patterns.
std::string share(const uvd::status_t& s) {
  std::string out = s.shard_count > 1 ? fmt::format("shard {}/{}", s.shard_index, s.shard_count)
                                      : std::string("every stream");
  if (!s.stream_patterns.empty()) out += " matching " + s.stream_patterns;
  return out;
}

std::string render_daemon(const uvd::status_t& s, double silent_s) {
  std::string out = fmt::format(
      "uvdd {}  {}{}  up {:.0f} s   encoder {} (dim {})   workers {}   tasks {}   errors {}\n",
      s.daemon_id.empty() ? "-" : s.daemon_id, share(s), s.answers_library ? ", library" : "",
      s.uptime_s, s.encoder, s.dim, s.workers, s.num_tasks, s.errors);
  if (silent_s > kSilentAfterSeconds) {
    std::string streams;
    for (const auto& st : s.streams) streams += " " + st.stream;
    return out + fmt::format("  SILENT for {:.0f} s: its streams are unserved:{}\n\n", silent_s,
                             streams.empty() ? " (none)" : streams);
  }
  out += "\n";
  out +=
      fmt::format("{:<20} {:<5} {:>6} {:>7} {:>7} {:>8} {:>8} {:>8} {:>7} {:>5} {:>8} {:>8}  {}\n",
                  "STREAM", "ROLE", "FPS", "GOAL", "DN", "REWARD", "RECV", "DROPPED", "REJECT",
                  "QUEUE", "P50 ms", "P99 ms", "TASK / EPISODE");
  for (const auto& st : s.streams) {
    const std::string goal =
        st.goal_index >= 0 ? fmt::format("{}/{}", st.goal_index, st.num_goals) : "-";
    out += fmt::format(
        "{:<20} {:<5} {:>6.1f} {:>7} {:>7.3f} {:>8.3f} {:>8} {:>8} {:>7} {:>5} {:>8.2f} {:>8.2f}  "
        "{}\n",
        st.stream, proto::frame_role_name(st.role), st.fps, goal, st.normalized_distance, st.reward,
        st.received, st.dropped, st.rejected, st.queue_depth, st.latency_p50_ms, st.latency_p99_ms,
        st.task_id.empty() ? st.episode : st.task_id + " / " + st.episode);
  }
  if (s.streams.empty()) out += "(no streams yet)\n";
  return out + "\n";
}

// Every daemon heard on the bus, by daemon id, with when it was last heard.
struct Fleet {
  std::map<std::string, std::pair<uvd::status_t, Clock::time_point>> daemons;

  std::string render(Clock::time_point now) const {
    std::string out;
    for (const auto& [id, entry] : daemons)
      out += render_daemon(entry.first, std::chrono::duration<double>(now - entry.second).count());
    return out;
  }
};

void run(const MonitorOptions& o) {
  auto client = connect(o.bus);
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  Fleet fleet;
  for (int shown = 0; o.count == 0 || shown < o.count; ++shown) {
    try {
      const uvd::status_t status = client->wait_status(timeout_of(o.bus));
      fleet.daemons[status.daemon_id] = {status, Clock::now()};
    } catch (const client::ClientError& e) {
      throw InputError(e.what());
    }
    // In place on a terminal (home + clear), one snapshot after another otherwise.
    std::cout << (tty ? "\033[H\033[J" : "") << fleet.render(Clock::now()) << (tty ? "" : "\n")
              << std::flush;
  }
}

}  // namespace

void add_monitor_command(CLI::App& app) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* command =
      app.add_subcommand("monitor", "Live view of every uvdd on the bus and its streams");
  command->add_option("--count", o->count, "Show this many heartbeats, then exit (0: forever)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_bus_options(command, o->bus);
  command->callback([o] { run(*o); });
}

}  // namespace uvd::cli
