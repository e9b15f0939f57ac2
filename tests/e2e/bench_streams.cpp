/// @file Load benchmark: N live streams of 224 x 224 JPEG at R Hz into a real uvdd process
/// (pixel encoder, real LCM over UDP) for UVD_BENCH_SECONDS (default 60) each; reports frames
/// dropped anywhere (daemon queue or never answered), how evenly the answers were spread over
/// the streams, frame-to-reward latency p50/p99 (frame utime to goal_t receipt in this
/// process) and the daemon's resident memory at the start and the end. With 2 daemons they
/// are --shard 0/2 and 1/2 on one data directory (counters summed over both). Run inside
/// tests/e2e/netns_run.sh; arguments are streams/rate/daemons:
///   tests/e2e/netns_run.sh build/bin/bench_streams --benchmark_filter='/16/30/1'
///   UVD_BENCH_SECONDS=600 tests/e2e/netns_run.sh build/bin/bench_streams
///       --benchmark_filter='/8/(30|120)/1'          (the soak, and 4x its rate)
///   tests/e2e/netns_run.sh build/bin/bench_streams --benchmark_filter='/8/120/'
///       (one daemon against two, side by side)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/lcm_url.h"
#include "tests/e2e/process.h"
#include "tests/fixtures/test_media.h"

namespace {

constexpr const char* kUrl = uvd::proto::kBuiltinLcmUrl;
constexpr int kFrames = 120;

double seconds_per_run() {
  const char* s = std::getenv("UVD_BENCH_SECONDS");
  return s ? std::atof(s) : 60.0;
}

std::vector<uvd::image_data_t> jpeg_frames() {
  std::vector<uvd::image_data_t> frames;
  for (int t = 0; t < kFrames; ++t)
    frames.push_back(uvd::proto::encode(uvd::encode::testing::scene_frame(t, kFrames / 3, 224, 224),
                                        uvd::image_data_t::ENCODING_JPEG));
  return frames;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * v.size()))];
}

void BM_LiveStreams(benchmark::State& state) {
  if (std::getenv("UVD_IN_NETNS") == nullptr) {
    state.SkipWithError("run inside tests/e2e/netns_run.sh");
    return;
  }
  const int streams = static_cast<int>(state.range(0));
  const double rate = static_cast<double>(state.range(1));
  const int num_daemons = static_cast<int>(state.range(2));
  const auto dir =
      std::filesystem::temp_directory_path() / ("uvd_bench_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const std::string prefix = "BENCH" + std::to_string(streams) + "_" +
                             std::to_string(state.range(1)) + "_" + std::to_string(num_daemons) +
                             "_";
  std::vector<std::unique_ptr<uvd::e2e::Process>> daemons;
  for (int i = 0; i < num_daemons; ++i)
    daemons.push_back(std::make_unique<uvd::e2e::Process>(
        std::vector<std::string>{UVDD_BIN, "--lcm-url", kUrl, "--prefix", prefix, "--data-dir",
                                 (dir / "data").string(), "--shard",
                                 std::to_string(i) + "/" + std::to_string(num_daemons),
                                 "--log-level", "warn"},
        dir.string() + "." + std::to_string(i) + ".log"));
  const auto frames = jpeg_frames();
  uvd::client::Client client({kUrl, prefix});
  // Every daemon up: a heartbeat of each shard heard.
  std::map<std::string, uvd::status_t> latest;  // by daemon id
  client.on_status([&](const uvd::status_t& s) { latest[s.daemon_id] = s; });
  for (int i = 0; static_cast<int>(latest.size()) < num_daemons; ++i) {
    client.handle(100);
    if (i > 100) {
      state.SkipWithError("uvdd did not start");
      return;
    }
  }
  auto send = [&](const std::string& stream, const std::string& episode, int index,
                  std::int8_t role, const uvd::image_data_t& image) {
    uvd::frame_t f{};
    f.utime = uvd::bus::now_utime();
    f.stream = stream;
    f.episode = episode;
    f.frame_index = index;
    f.role = role;
    f.image = image;
    client.send_frame(f);
  };
  client.begin_demo("demo", "task");
  for (int t = 0; t < kFrames; ++t) {
    send("demo", "task", t, uvd::frame_t::ROLE_DEMO, frames[t]);
    client.handle(2);
  }
  client.end_demo("demo", "task", kFrames);
  client.wait_final_subgoals("demo", "task");
  for (int s = 0; s < streams; ++s) client.follow_task("s" + std::to_string(s), "task");

  std::vector<double> latencies_ms;
  std::int64_t answered = 0;
  std::map<std::string, std::int64_t> answered_by_stream;
  client.on_goal([&](const uvd::goal_t& g) {
    latencies_ms.push_back(static_cast<double>(uvd::bus::now_utime() - g.frame_utime) / 1000.0);
    ++answered;
    ++answered_by_stream[g.stream];
  });
  const auto total_rss_mib = [&] {
    double sum = 0;
    for (const auto& d : daemons) sum += uvd::e2e::rss_mib(d->pid());
    return sum;
  };
  const double rss_start_mib = total_rss_mib();
  std::int64_t errors = 0;
  client.on_error([&](const uvd::error_t&) { ++errors; });

  std::int64_t sent = 0;
  const double seconds = seconds_per_run();
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const int ticks = static_cast<int>(seconds * rate);
    for (int tick = 0; tick < ticks; ++tick) {
      for (int s = 0; s < streams; ++s) {
        // Streams are spread evenly over each 1/30 s period, as independent cameras are.
        const auto due =
            start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>((tick + s / double(streams)) / rate));
        // Wait in handle() (at least 1 ms, never spinning: this process shares the cores).
        for (auto now = std::chrono::steady_clock::now(); now < due;
             now = std::chrono::steady_clock::now())
          client.handle(static_cast<int>(std::max<std::int64_t>(
              1, std::chrono::duration_cast<std::chrono::milliseconds>(due - now).count())));
        send("s" + std::to_string(s), "run", tick, uvd::frame_t::ROLE_LIVE, frames[tick % kFrames]);
        ++sent;
      }
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (answered < sent && std::chrono::steady_clock::now() < deadline) client.handle(20);
  }
  const double rss_end_mib = total_rss_mib();
  latest.clear();  // heartbeats after the last frame, one per daemon
  for (int i = 0; static_cast<int>(latest.size()) < num_daemons && i < 50; ++i) client.handle(100);
  std::int64_t dropped = 0, received = 0;
  for (const auto& [id, status] : latest)
    for (const auto& st : status.streams) {
      if (st.stream == "demo") continue;
      dropped += st.dropped;
      received += st.received;
    }
  state.counters["streams"] = streams;
  state.counters["daemons"] = num_daemons;
  state.counters["answered_per_s"] = static_cast<double>(answered) / seconds;
  state.counters["frames_sent"] = static_cast<double>(sent);
  state.counters["daemon_received"] = static_cast<double>(received);
  state.counters["daemon_dropped"] = static_cast<double>(dropped);
  state.counters["unanswered"] = static_cast<double>(sent - answered);
  state.counters["errors"] = static_cast<double>(errors);
  state.counters["latency_p50_ms"] = percentile(latencies_ms, 50);
  state.counters["latency_p99_ms"] = percentile(latencies_ms, 99);
  // Fairness: the least and the most answered stream, as a share of what each one sent.
  std::int64_t least = sent, most = 0;
  for (int s = 0; s < streams; ++s) {
    const std::int64_t n = answered_by_stream["s" + std::to_string(s)];
    least = std::min(least, n);
    most = std::max(most, n);
  }
  const double per_stream = static_cast<double>(sent) / streams;
  state.counters["rate_hz"] = rate;
  state.counters["least_answered_pct"] = 100.0 * static_cast<double>(least) / per_stream;
  state.counters["most_answered_pct"] = 100.0 * static_cast<double>(most) / per_stream;
  state.counters["rss_start_mib"] = rss_start_mib;
  state.counters["rss_end_mib"] = rss_end_mib;
  state.counters["zero_drops"] = (dropped == 0 && answered == sent && errors == 0) ? 1 : 0;
  for (auto& d : daemons) d->signal(SIGTERM);
  for (auto& d : daemons) d->wait();
  std::filesystem::remove_all(dir);
}

BENCHMARK(BM_LiveStreams)
    ->Args({1, 30, 1})
    ->ArgsProduct({benchmark::CreateDenseRange(4, 32, 2), {30}, {1, 2}})
    ->ArgsProduct({{8, 16, 24, 32}, {120}, {1, 2}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
