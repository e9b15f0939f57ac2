/// @file `uvd-policy table`: the paper's Table I in our kitchen (in-domain and out-of-domain
/// success and completion per goal-label method, mean and std over partition seeds). Prints the
/// table, writes OUT/table.json and OUT/table.png, and its wall time.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "clients/policy/app/commands.h"
#include "clients/policy/app/policy_options.h"
#include "clients/policy/policy.h"
#include "clients/policy/table_sweep.h"
#include "clients/term/progress_bar.h"
#include "daemon/report/bar_chart.h"
#include "daemon/report/plot.h"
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

nlohmann::json mean_std_json(const MeanStd& m) { return {{"mean", m.mean}, {"std", m.std}}; }

nlohmann::json result_json(const SweepSpec& spec, const SweepResult& r, const PolicyConfig& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SweepRow& row : r.rows) {
    rows.push_back({{"method", row.method},
                    {"id_success", mean_std_json(row.id_success)},
                    {"id_completion", mean_std_json(row.id_completion)},
                    {"ood_success", mean_std_json(row.ood_success)},
                    {"ood_completion", mean_std_json(row.ood_completion)},
                    {"id_new_success", mean_std_json(row.id_new_success)},
                    {"id_new_completion", mean_std_json(row.id_new_completion)},
                    {"ood_new_success", mean_std_json(row.ood_new_success)},
                    {"ood_new_completion", mean_std_json(row.ood_new_completion)}});
  }
  nlohmann::json cells = nlohmann::json::array();
  for (const SweepCell& cell : r.cells) {
    nlohmann::json rollouts = nlohmann::json::array();
    for (const SweepRollout& rollout : cell.rollouts) {
      rollouts.push_back(
          {{"task_order", sim::format_task_order(sim::all_orders(spec.task_set)[rollout.order])},
           {"seed", rollout.seed},
           {"new_start", rollout.new_start},
           {"completed", rollout.completed},
           {"steps", rollout.steps}});
    }
    cells.push_back({{"method", cell.method},
                     {"partition", cell.partition},
                     {"training_orders", cell.training_orders},
                     {"held_out_orders", cell.held_out_orders},
                     {"id_success", cell.in_domain.success()},
                     {"id_completion", cell.in_domain.completion()},
                     {"ood_success", cell.out_of_domain.success()},
                     {"ood_completion", cell.out_of_domain.completion()},
                     {"id_rollouts", cell.in_domain.rollouts},
                     {"ood_rollouts", cell.out_of_domain.rollouts},
                     {"id_new_success", cell.in_domain_new.success()},
                     {"id_new_completion", cell.in_domain_new.completion()},
                     {"ood_new_success", cell.out_of_domain_new.success()},
                     {"ood_new_completion", cell.out_of_domain_new.completion()},
                     {"id_new_rollouts", cell.in_domain_new.rollouts},
                     {"ood_new_rollouts", cell.out_of_domain_new.rollouts},
                     {"final_loss", cell.final_loss},
                     {"train_seconds", cell.train_seconds},
                     {"rollouts", rollouts}});
  }
  return {{"encoder", c.encoder},
          {"partitions", spec.partitions},
          {"held_out", spec.held_out},
          {"demos_per_order", spec.demos_per_order},
          {"rollouts_per_order", spec.rollouts_per_order},
          {"new_start_rollouts", spec.new_start_rollouts},
          {"dart_noise", spec.dart_noise},
          {"drop_idle", spec.train.drop_idle},
          {"input_dim", spec.train.input_dim},
          {"learning_rate", spec.train.learning_rate},
          {"timing", c.timing},
          {"width", spec.width},
          {"height", spec.height},
          {"steps", spec.train.steps},
          {"batch_size", spec.train.batch_size},
          {"rollout_max_steps", spec.rollout_max_steps},
          {"demos", r.demos},
          {"failed_demos", r.failed_demos},
          {"demo_frames", r.demo_frames},
          {"demo_seconds", r.demo_seconds},
          {"train_seconds", r.train_seconds},
          {"rollout_seconds", r.rollout_seconds},
          {"wall_seconds", r.wall_seconds},
          {"rows", rows},
          {"cells", cells}};
}

void write_chart(const std::string& path, const SweepResult& r, const PolicyConfig& c) {
  report::BarChart chart;
  chart.title = fmt::format(
      "GCBC in the kitchen: success and completion ({} encoder, mean +- std "
      "over {} partitions)",
      c.encoder, c.partitions);
  chart.y_label = "fraction";
  chart.groups = {"in-domain success", "in-domain completion", "out-of-domain success",
                  "out-of-domain completion"};
  const bool new_starts = c.new_start_rollouts > 0;
  if (new_starts) {
    chart.groups.insert(chart.groups.end(), {"new states: in-domain completion",
                                             "new states: out-of-domain completion"});
  }
  int colour = 0;
  for (const SweepRow& row : r.rows) {
    report::BarSeries s;
    s.label = row.method;
    s.colour = report::palette(colour++);
    for (const MeanStd* m :
         {&row.id_success, &row.id_completion, &row.ood_success, &row.ood_completion}) {
      s.values.push_back(m->mean);
      s.errors.push_back(m->std);
    }
    if (new_starts) {
      for (const MeanStd* m : {&row.id_new_completion, &row.ood_new_completion}) {
        s.values.push_back(m->mean);
        s.errors.push_back(m->std);
      }
    }
    chart.series.push_back(s);
  }
  report::write_png(path, report::render_bar_chart(chart));
}

void run(const PolicyConfig& config) {
  require(config.out, "out");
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
  spec.decompose = decompose_params(config);
  spec.relay = relay_params(config);
  spec.expert = sim::ExpertParams::with_timing(sim::parse_expert_timing(config.timing, "--timing"));
  spec.width = config.width;
  spec.height = config.height;
  spec.rollout_max_steps = config.max_steps;
  spec.seed = config.seed;
  validate(spec);
  const int threads = set_torch_threads(config.threads);
  auto encoder = encode::make_encoder(config.encoder);
  std::filesystem::create_directories(config.out);

  std::printf(
      "table: %d orders, %d held out per partition, %d partitions, %d demos per order (%s "
      "timing, DART %.3g m), %zu methods, %d steps x batch %d (input %d-d, idle < %.3g m left "
      "out), %d rollout(s) per order from its demos' starts + %d from new states, max %d steps, "
      "encoder %s, %dx%d, %d threads\n",
      static_cast<int>(sim::all_orders(spec.task_set).size()), spec.held_out, spec.partitions,
      spec.demos_per_order, config.timing.c_str(), spec.dart_noise, spec.methods.size(),
      spec.train.steps, spec.train.batch_size, spec.train.input_dim, spec.train.drop_idle,
      spec.rollouts_per_order, spec.new_start_rollouts, spec.rollout_max_steps,
      encoder->name().c_str(), spec.width, spec.height, threads);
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
        if (config.quiet) return;
        if (bars) std::fprintf(stderr, "\r\033[K");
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
      });
  train_bar.finish();

  const auto cell = [](const MeanStd& m) { return fmt::format("{:.3f} +- {:.3f}", m.mean, m.std); };
  const auto print_rows = [&](const char* title, auto... metrics) {
    std::printf("\n%s\n%-12s %-22s %-22s %-22s %-22s\n", title, "method", "in-domain success",
                "in-domain completion", "out-of-domain success", "out-of-domain completion");
    for (const SweepRow& row : r.rows) {
      std::printf("%-12s", row.method.c_str());
      for (const auto metric : {metrics...}) std::printf(" %-22s", cell(row.*metric).c_str());
      std::printf("\n");
    }
  };
  print_rows("From the conditioning demonstrations' initial states (the authors' protocol):",
             &SweepRow::id_success, &SweepRow::id_completion, &SweepRow::ood_success,
             &SweepRow::ood_completion);
  if (spec.new_start_rollouts > 0) {
    print_rows("From new initial states:", &SweepRow::id_new_success, &SweepRow::id_new_completion,
               &SweepRow::ood_new_success, &SweepRow::ood_new_completion);
  }
  std::printf(
      "table: %d demos recorded (%d failed, dropped), %d frames; demos %.0f s, training %.0f s, "
      "rollouts %.0f s; wall time %.1f min\n",
      r.demos, r.failed_demos, r.demo_frames, r.demo_seconds, r.train_seconds, r.rollout_seconds,
      r.wall_seconds / 60.0);
  const std::filesystem::path out(config.out);
  std::ofstream json(out / "table.json");
  json << result_json(spec, r, config).dump(2) << "\n";
  if (!json) throw std::runtime_error("cannot write " + (out / "table.json").string());
  write_chart((out / "table.png").string(), r, config);
  std::printf("table: wrote %s and %s\n", (out / "table.json").c_str(),
              (out / "table.png").c_str());
}

}  // namespace

void add_table_command(CLI::App& app) {
  add_policy_command(app, "table",
                     "Table I in the kitchen: train every label method on each partition's "
                     "training orders, roll out in-domain and out-of-domain",
                     run);
}

}  // namespace uvd::policy
