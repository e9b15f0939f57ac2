/// @file `uvd-sim record`: the scripted expert performs a task order; every frame is streamed to
/// uvdd as a demo at the control rate; prints the daemon's subgoals next to the ground truth.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/demo_report.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {
    "order",  "seed",    "width",           "height", "max-steps", "lcm-url", "prefix",
    "stream", "episode", "goal-timeout-ms", "rate",   "report",    "timing",  "quiet"};

std::string join(const std::vector<int>& values) {
  std::string out;
  for (int v : values) out += (out.empty() ? "" : " ") + std::to_string(v);
  return out;
}

void run(const SimConfig& config) {
  const std::vector<Subtask> order = parse_task_order(config.order);
  const std::string episode_id =
      config.episode.empty() ? default_episode_id(order, config.seed) : config.episode;
  auto bus = bus::make_lcm_bus(config.lcm_url);
  client::Client client(*bus, config.prefix);
  client.on_error([](const uvd::error_t& e) {
    std::cerr << "uvdd error on " << e.stream << "/" << e.episode << " frame " << e.frame_index
              << ": " << e.text << "\n";
  });
  std::cout << "record: waiting for uvdd on " << config.lcm_url << " ...\n" << std::flush;
  const uvd::status_t status =
      client.wait_status(std::chrono::milliseconds(config.goal_timeout_ms + 2000));
  std::cout << "record: uvdd is up (encoder " << status.encoder << "); demo '" << episode_id
            << "' = " << format_task_order(order) << ", seed " << config.seed << "\n";

  KitchenEnv env;
  Renderer renderer(env.model(), config.width, config.height);
  EpisodeSpec spec;
  spec.order = order;
  spec.seed = config.seed;
  spec.max_steps = config.max_steps;
  spec.expert = ExpertParams::with_timing(parse_expert_timing(config.timing, "--timing"));
  client.begin_demo(config.stream, episode_id);
  const auto period = std::chrono::duration<double>(config.rate > 0 ? 1.0 / config.rate : 0.0);
  auto next = std::chrono::steady_clock::now();
  const Episode episode = run_expert_episode(env, renderer, spec, [&](int t, const cv::Mat& rgb) {
    // JPEG, as a camera streams it and as the live frames of a rollout arrive: a policy trained
    // on `uvd-sim generate` data (embedded after the same JPEG round trip) then sees subgoal
    // embeddings like those it learned from. (Lossless PNG demos moved every subgoal embedding
    // off the training distribution: the main-job demo's policy completed 0 of 4 subtasks over
    // the bus where the same model, seed and demo completed 3 in process.)
    client.send_frame(config.stream, episode_id, t, client::Role::kDemo, rgb,
                      client::Encoding::kJpeg);
    client.handle(0);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  });
  std::cout << "record: sent " << episode.size() << " frames; waiting for the subgoals\n"
            << std::flush;
  const uvd::subgoals_t subgoals =
      client.finish_demo(config.stream, episode_id, episode.size(),
                         std::chrono::milliseconds(config.goal_timeout_ms * 10));
  const std::vector<int> uvd(subgoals.subgoal_frames.begin(), subgoals.subgoal_frames.end());
  std::cout << "record: uvdd announced " << subgoals.num_subgoals << " subgoals for task '"
            << episode_id << "'" << (subgoals.stored ? " (stored)" : " (NOT stored)") << ": "
            << join(uvd) << "\n"
            << "record: ground-truth completions (" << format_task_order(order)
            << "): " << join(episode.completion_frames())
            << (episode.success() ? "" : " (expert incomplete)") << "\n";
  if (!config.report.empty()) {
    const std::filesystem::path dir(config.report);
    write_episode(episode, (dir / "demo").string(), VideoFormat::kPng);
    const DemoReportFiles files = write_demo_report(episode, uvd, dir.string());
    std::cout << "record: offline decomposition of the same frames (pixel encoder, defaults) "
              << (files.offline_matches ? "gives the same subgoals" : "DIFFERS from uvdd's")
              << "\n";
    nlohmann::json json = {
        {"task_id", episode_id},     {"task_order", format_task_order(order)},
        {"seed", config.seed},       {"num_frames", episode.size()},
        {"subgoals", uvd},           {"budgets", subgoals.budgets},
        {"stored", subgoals.stored}, {"ground_truth_completions", episode.completion_frames()}};
    std::ofstream(dir / "demo_subgoals.json") << json.dump(2) << "\n";
    std::cout << "record: report files in " << dir.string() << "\n";
  }
  if (!subgoals.stored) throw std::runtime_error("uvdd did not store task '" + episode_id + "'");
}

}  // namespace

void add_record_command(CLI::App& app) {
  add_sim_command(app, "record",
                  "Stream an expert demonstration to uvdd and print the subgoals it announces",
                  kOptions, run);
}

}  // namespace uvd::sim
