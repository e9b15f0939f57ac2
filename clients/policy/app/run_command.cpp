/// @file `uvd-policy run` and `uvd-policy-run`: the learned policy as a process on the LCM bus
/// (PolicyProcess), answering a rollout's observations until SIGINT/SIGTERM or --max-actions;
/// prints the actions answered and the per-action latency (observation received -> action
/// published).

#include <algorithm>
#include <cstdio>
#include <vector>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/policy_model.h"
#include "clients/policy/policy_process.h"
#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "daemon/options/stop_signal.h"

namespace uvd::policy {
namespace {

void run(const PolicyConfig& config) {
  require(config.model, "model");
  require(config.stream, "stream");
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  PolicyModel model = load_policy_model(config.model, *encoder);
  auto bus = bus::make_lcm_bus(config.lcm_url);
  PolicyProcessOptions options;
  options.stream = config.stream;
  options.prefix = config.prefix;
  options.goal_timeout = std::chrono::milliseconds(config.goal_timeout_ms);
  options.quiet = config.quiet;
  PolicyProcess process(*bus, *encoder, model, options);
  options::install_stop_handlers();
  std::printf(
      "policy: model %s (labels %s, encoder %s) answering stream '%s' on %sSIM_OBS, %d torch "
      "threads (Ctrl-C to stop)\n",
      config.model.c_str(), model.card.labels.c_str(), encoder->name().c_str(),
      config.stream.c_str(), config.prefix.c_str(), threads);
  std::fflush(stdout);
  while (!options::stop_requested() &&
         (config.max_actions == 0 || process.answered() < config.max_actions)) {
    process.poll(100);
    std::fflush(stdout);
  }
  const std::vector<double>& latency = process.latencies_ms();
  std::printf(
      "policy: %lld actions answered, %lld errors; latency observation -> action p50 %.2f ms, "
      "p99 %.2f ms\n",
      static_cast<long long>(process.answered()), static_cast<long long>(process.errors()),
      percentile(latency, 0.5), percentile(latency, 0.99));
}

}  // namespace

void add_run_command(CLI::App& app) {
  add_policy_command(app, "run",
                     "The policy as a process on the LCM bus: answers the sim's observations of a "
                     "stream with actions, conditioned on uvdd's goals (sees only the camera and "
                     "the proprioception)",
                     run);
}

void add_run_options(CLI::App& app) { add_policy_options(app, "run", run); }

}  // namespace uvd::policy
