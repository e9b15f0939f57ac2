/// @file `uvd-policy table`: the paper's Table I in our kitchen (in-domain and out-of-domain
/// success and completion per goal-label method, mean and std over partition seeds). Prints the
/// table, writes OUT/table.json and OUT/table.png, and its wall time. As a job array: `--cell I`
/// runs one (method, partition) cell into OUT/cells/cell-I.json, `--summarize` makes the table
/// of all of them, `--list-cells` lists them (deploy/slurm/submit-table.sh).

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/app/table_report.h"
#include "clients/policy/policy.h"
#include "clients/policy/proprio_entries.h"
#include "clients/policy/table_sweep.h"
#include "clients/term/progress_bar.h"
#include "sim/expert.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

std::vector<LabelMethod> parse_methods(const std::string& text) {
  std::vector<LabelMethod> methods;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) methods.push_back(parse_label_method(item, "--methods"));
  if (methods.empty()) throw std::invalid_argument("--methods: none given");
  return methods;
}

std::filesystem::path cell_file(const std::string& out, int cell) {
  return std::filesystem::path(out) / "cells" / ("cell-" + std::to_string(cell) + ".json");
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream file(path);
  file << j.dump(2) << "\n";
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

// The job array's summary: every cell's file (a one-cell table) read back into one result.
SweepResult read_cells(const SweepSpec& spec, const std::string& out) {
  SweepResult r;
  for (int c = 0; c < cell_count(spec); ++c) {
    const std::filesystem::path path = cell_file(out, c);
    std::ifstream file(path);
    if (!file) {
      throw std::invalid_argument(path.string() + ": cannot open (has cell " + std::to_string(c) +
                                  " of " + std::to_string(cell_count(spec)) + " run?)");
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(file);
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(path.string() + ": not JSON (" + e.what() + ")");
    }
    const nlohmann::json cells = j.value("cells", nlohmann::json::array());
    if (cells.size() != 1) throw std::invalid_argument(path.string() + ": field 'cells': not one");
    SweepCell cell = cell_from_json(cells[0], path.string());
    const std::string method = spec.methods[c / spec.partitions].name();
    if (cell.method != method || cell.partition != c % spec.partitions) {
      throw std::invalid_argument(path.string() + ": holds " + cell.method + " partition " +
                                  std::to_string(cell.partition) + ", expected " + method +
                                  " partition " + std::to_string(c % spec.partitions) +
                                  " (another table's options?)");
    }
    r.cells.push_back(std::move(cell));
    // Every cell records the same demonstrations; the cells run side by side.
    r.demos = j.value("demos", 0);
    r.failed_demos = j.value("failed_demos", 0);
    r.demo_frames = j.value("demo_frames", 0);
    r.demo_seconds = std::max(r.demo_seconds, j.value("demo_seconds", 0.0));
    r.train_seconds += j.value("train_seconds", 0.0);
    r.rollout_seconds += j.value("rollout_seconds", 0.0);
    r.wall_seconds = std::max(r.wall_seconds, j.value("wall_seconds", 0.0));
  }
  r.rows = summarize_cells(spec.methods, r.cells);
  return r;
}

void print_cell(const SweepCell& cell) {
  std::printf(
      "table: %-10s partition %d: loss %.4f, trained in %.0f s; in-domain success %.3f "
      "completion %.3f, out-of-domain success %.3f completion %.3f; new initial states: "
      "in-domain %.3f / %.3f, out-of-domain %.3f / %.3f\n",
      cell.method.c_str(), cell.partition, cell.final_loss, cell.train_seconds,
      cell.in_domain.success(), cell.in_domain.completion(), cell.out_of_domain.success(),
      cell.out_of_domain.completion(), cell.in_domain_new.success(),
      cell.in_domain_new.completion(), cell.out_of_domain_new.success(),
      cell.out_of_domain_new.completion());
  std::fflush(stdout);
}

SweepSpec sweep_spec(const PolicyConfig& config) {
  SweepSpec spec;
  spec.task_set = sim::parse_task_order(config.tasks);
  spec.partitions = config.partitions;
  spec.held_out = config.held_out;
  spec.demos_per_order = config.demos_per_order;
  spec.rollouts_per_order = config.rollouts;
  spec.new_start_rollouts = config.new_start_rollouts;
  spec.dart_noise = config.dart_noise;
  spec.methods = parse_methods(config.methods);
  spec.train = train_options(config);
  spec.train.proprio_ignore = proprio_entries(config.proprio_ignore);
  spec.decompose = decompose_params(config);
  spec.relay = relay_params(config);
  spec.expert = sim::ExpertParams::with_timing(sim::parse_expert_timing(config.timing, "--timing"));
  spec.width = config.width;
  spec.height = config.height;
  spec.rollout_max_steps = config.max_steps;
  spec.seed = config.seed;
  spec.only_cell = config.cell;
  validate(spec);
  return spec;
}

// Prints both tables and the totals, writes table.json and table.png.
void write_table(const SweepSpec& spec, const SweepResult& r, const TableLabels& labels,
                 const std::string& out_dir) {
  print_tables(spec, r.rows);
  std::printf(
      "table: %d demos recorded (%d failed, dropped), %d frames; demos %.0f s, training %.0f s, "
      "rollouts %.0f s; wall time %.1f min\n",
      r.demos, r.failed_demos, r.demo_frames, r.demo_seconds, r.train_seconds, r.rollout_seconds,
      r.wall_seconds / 60.0);
  const std::filesystem::path out(out_dir);
  write_json(out / "table.json", table_json(spec, r, labels));
  write_table_chart((out / "table.png").string(), spec, r.rows, labels);
  std::printf("table: wrote %s and %s\n", (out / "table.json").c_str(),
              (out / "table.png").c_str());
}

void run(const PolicyConfig& config) {
  require(config.out, "out");
  const SweepSpec spec = sweep_spec(config);
  const TableLabels labels{config.encoder, config.subgoal_encoder, config.timing};
  if (config.list_cells) {
    for (int c = 0; c < cell_count(spec); ++c) {
      std::printf("%d %s %d\n", c, spec.methods[c / spec.partitions].name().c_str(),
                  c % spec.partitions);
    }
    return;
  }
  if (config.summarize) {
    write_table(spec, read_cells(spec, config.out), labels, config.out);
    return;
  }
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  std::unique_ptr<encode::Encoder> subgoal_encoder;
  if (!config.subgoal_encoder.empty())
    subgoal_encoder = encode::make_encoder(config.subgoal_encoder);
  std::filesystem::create_directories(config.out);

  std::printf(
      "table: %d orders, %d held out per partition, %d partitions, %d demos per order (%s "
      "timing, DART %.3g m), %zu methods, %d steps x batch %d (input %d-d, idle < %.3g m left "
      "out, %zu proprioception entries ignored, grasp frames x%d, lead %d), %d rollout(s) per "
      "order from "
      "its demos' starts + %d from new states, max %d steps, "
      "encoder %s%s, %dx%d, %d threads%s\n",
      static_cast<int>(sim::all_orders(spec.task_set).size()), spec.held_out, spec.partitions,
      spec.demos_per_order, config.timing.c_str(), spec.dart_noise, spec.methods.size(),
      spec.train.steps, spec.train.batch_size, spec.train.input_dim, spec.train.drop_idle,
      spec.train.proprio_ignore.size(), spec.train.grasp_weight, spec.train.grasp_lead,
      spec.rollouts_per_order, spec.new_start_rollouts, spec.rollout_max_steps,
      encoder->name().c_str(),
      subgoal_encoder ? (" (UVD on " + subgoal_encoder->name() + ")").c_str() : "", spec.width,
      spec.height, threads,
      spec.only_cell < 0 ? "" : fmt::format("; cell {} only", spec.only_cell).c_str());
  std::fflush(stdout);

  const bool bars = !config.quiet && term::stderr_is_terminal();
  term::ProgressBar demos_bar("demos", bars, "demos", "demos/s");
  term::ProgressBar train_bar("train", bars, "steps", "steps/s");
  const SweepResult r = run_sweep(
      spec, *encoder,
      [&](const std::string& phase, int done, int total) {
        if (phase == "demos") {
          demos_bar.update(done, total);
          if (done == total) demos_bar.finish();
        } else {
          train_bar.update(done, total);
        }
      },
      [&](const SweepCell& cell) {
        // Every cell's line, --quiet too: a run of hours shows its results as they come.
        if (bars) std::fprintf(stderr, "\r\033[K");
        print_cell(cell);
      },
      subgoal_encoder.get());
  train_bar.finish();
  if (spec.only_cell < 0) {
    write_table(spec, r, labels, config.out);
    return;
  }
  // One task of a job array: its cell, as a one-cell table, for --summarize.
  const std::filesystem::path path = cell_file(config.out, spec.only_cell);
  std::filesystem::create_directories(path.parent_path());
  write_json(path, table_json(spec, r, labels));
  std::printf("table: cell %d done in %.1f min; wrote %s\n", spec.only_cell, r.wall_seconds / 60.0,
              path.c_str());
}

}  // namespace

void add_table_command(CLI::App& app) {
  add_policy_command(app, "table",
                     "Table I in the kitchen: train every label method on each partition's "
                     "training orders, roll out in-domain and out-of-domain",
                     run);
}

}  // namespace uvd::policy
