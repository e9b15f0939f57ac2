/// @file `uvd monitor`: a live terminal view of every stream of uvdd, refreshed in place.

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

namespace uvd::cli {
namespace {

struct MonitorOptions {
  int count = 0;  // heartbeats to show, 0 = until interrupted
  BusOptions bus;
};

const char* role_name(std::int8_t role) {
  switch (role) {
    case uvd::frame_t::ROLE_DEMO:
      return "demo";
    case uvd::frame_t::ROLE_LIVE:
      return "live";
    case uvd::frame_t::ROLE_EMBED_ONLY:
      return "embed";
    default:
      return "-";
  }
}

std::string render(const uvd::status_t& s) {
  std::string out =
      fmt::format("uvdd  up {:.0f} s   encoder {} (dim {})   workers {}   tasks {}   errors {}\n\n",
                  s.uptime_s, s.encoder, s.dim, s.workers, s.num_tasks, s.errors);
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
        st.stream, role_name(st.role), st.fps, goal, st.normalized_distance, st.reward, st.received,
        st.dropped, st.rejected, st.queue_depth, st.latency_p50_ms, st.latency_p99_ms,
        st.task_id.empty() ? st.episode : st.task_id + " / " + st.episode);
  }
  if (s.streams.empty()) out += "(no streams yet)\n";
  return out;
}

void run(const MonitorOptions& o) {
  auto client = connect(o.bus);
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  for (int shown = 0; o.count == 0 || shown < o.count; ++shown) {
    uvd::status_t status{};
    try {
      status = client->wait_status(timeout_of(o.bus));
    } catch (const client::ClientError& e) {
      throw InputError(e.what());
    }
    // In place on a terminal (home + clear), one snapshot after another otherwise.
    std::cout << (tty ? "\033[H\033[J" : "") << render(status) << (tty ? "" : "\n") << std::flush;
  }
}

}  // namespace

void add_monitor_command(CLI::App& app) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* command = app.add_subcommand("monitor", "Live view of every stream of uvdd");
  command->add_option("--count", o->count, "Show this many heartbeats, then exit (0: forever)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_bus_options(command, o->bus);
  command->callback([o] { run(*o); });
}

}  // namespace uvd::cli
