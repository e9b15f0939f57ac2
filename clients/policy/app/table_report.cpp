#include "clients/policy/app/table_report.h"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>

#include "daemon/report/bar_chart.h"
#include "daemon/report/plot.h"
#include "sim/subtask.h"

namespace uvd::policy {
namespace {

nlohmann::json mean_std_json(const MeanStd& m) { return {{"mean", m.mean}, {"std", m.std}}; }

nlohmann::json tally_json(const RolloutTally& t) {
  return {{"rollouts", t.rollouts},   {"successes", t.successes}, {"subtasks", t.subtasks},
          {"completed", t.completed}, {"success", t.success()},   {"completion", t.completion()}};
}

// The protocols' tallies of a cell, by their names in the files.
struct NamedTally {
  const char* name;
  RolloutTally SweepCell::*tally;
};
constexpr NamedTally kTallies[] = {{"in_domain", &SweepCell::in_domain},
                                   {"out_of_domain", &SweepCell::out_of_domain},
                                   {"in_domain_new", &SweepCell::in_domain_new},
                                   {"out_of_domain_new", &SweepCell::out_of_domain_new}};

// A field of a cell file, or an error naming the file and the field.
template <typename T>
T field(const nlohmann::json& j, const char* name, const std::string& source) {
  try {
    return j.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(source + ": field '" + name + "' is missing or of the wrong type");
  }
}

nlohmann::json row_json(const SweepRow& row) {
  return {{"method", row.method},
          {"id_success", mean_std_json(row.id_success)},
          {"id_completion", mean_std_json(row.id_completion)},
          {"ood_success", mean_std_json(row.ood_success)},
          {"ood_completion", mean_std_json(row.ood_completion)},
          {"id_new_success", mean_std_json(row.id_new_success)},
          {"id_new_completion", mean_std_json(row.id_new_completion)},
          {"ood_new_success", mean_std_json(row.ood_new_success)},
          {"ood_new_completion", mean_std_json(row.ood_new_completion)}};
}

}  // namespace

nlohmann::json cell_json(const SweepSpec& spec, const SweepCell& cell) {
  const std::vector<std::vector<sim::Subtask>> orders = sim::all_orders(spec.task_set);
  nlohmann::json rollouts = nlohmann::json::array();
  for (const SweepRollout& rollout : cell.rollouts) {
    rollouts.push_back({{"order", rollout.order},
                        {"task_order", sim::format_task_order(orders.at(rollout.order))},
                        {"seed", rollout.seed},
                        {"new_start", rollout.new_start},
                        {"completed", rollout.completed},
                        {"steps", rollout.steps},
                        {"subgoals", rollout.subgoals}});
  }
  nlohmann::json j = {{"method", cell.method},
                      {"partition", cell.partition},
                      {"training_orders", cell.training_orders},
                      {"held_out_orders", cell.held_out_orders},
                      {"final_loss", cell.final_loss},
                      {"train_seconds", cell.train_seconds},
                      {"rollouts", rollouts}};
  for (const NamedTally& t : kTallies) j[t.name] = tally_json(cell.*t.tally);
  return j;
}

SweepCell cell_from_json(const nlohmann::json& j, const std::string& source) {
  SweepCell cell;
  cell.method = field<std::string>(j, "method", source);
  cell.partition = field<int>(j, "partition", source);
  cell.training_orders = field<std::vector<std::string>>(j, "training_orders", source);
  cell.held_out_orders = field<std::vector<std::string>>(j, "held_out_orders", source);
  cell.final_loss = field<double>(j, "final_loss", source);
  cell.train_seconds = field<double>(j, "train_seconds", source);
  for (const NamedTally& t : kTallies) {
    const nlohmann::json tally = field<nlohmann::json>(j, t.name, source);
    const std::string where = source + ": " + t.name;
    RolloutTally& out = cell.*t.tally;
    out.rollouts = field<int>(tally, "rollouts", where);
    out.successes = field<int>(tally, "successes", where);
    out.subtasks = field<int>(tally, "subtasks", where);
    out.completed = field<int>(tally, "completed", where);
  }
  for (const nlohmann::json& r : field<nlohmann::json>(j, "rollouts", source)) {
    cell.rollouts.push_back({field<int>(r, "order", source + ": rollouts"),
                             field<std::uint64_t>(r, "seed", source + ": rollouts"),
                             field<bool>(r, "new_start", source + ": rollouts"),
                             field<int>(r, "completed", source + ": rollouts"),
                             field<int>(r, "steps", source + ": rollouts"),
                             field<std::vector<int>>(r, "subgoals", source + ": rollouts")});
  }
  return cell;
}

nlohmann::json table_json(const SweepSpec& spec, const SweepResult& r, const TableLabels& labels) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SweepRow& row : r.rows) rows.push_back(row_json(row));
  nlohmann::json cells = nlohmann::json::array();
  for (const SweepCell& cell : r.cells) cells.push_back(cell_json(spec, cell));
  return {
      {"encoder", labels.encoder},
      {"subgoal_encoder", labels.subgoal_encoder.empty() ? labels.encoder : labels.subgoal_encoder},
      {"partitions", spec.partitions},
      {"held_out", spec.held_out},
      {"demos_per_order", spec.demos_per_order},
      {"rollouts_per_order", spec.rollouts_per_order},
      {"new_start_rollouts", spec.new_start_rollouts},
      {"dart_noise", spec.dart_noise},
      {"drop_idle", spec.train.drop_idle},
      {"input_dim", spec.train.input_dim},
      {"proprio_ignored", spec.train.proprio_ignore},
      {"grasp_weight", spec.train.grasp_weight},
      {"grasp_lead", spec.train.grasp_lead},
      {"learning_rate", spec.train.learning_rate},
      {"timing", labels.timing},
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

void print_tables(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  const auto cell = [](const MeanStd& m) { return fmt::format("{:.3f} +- {:.3f}", m.mean, m.std); };
  const auto print_rows = [&](const char* title, auto... metrics) {
    std::printf("\n%s\n%-12s %-22s %-22s %-22s %-22s\n", title, "method", "in-domain success",
                "in-domain completion", "out-of-domain success", "out-of-domain completion");
    for (const SweepRow& row : rows) {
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
}

void write_table_chart(const std::string& path, const SweepSpec& spec,
                       const std::vector<SweepRow>& rows, const TableLabels& labels) {
  report::BarChart chart;
  chart.title = fmt::format(
      "GCBC in the kitchen: success and completion ({} encoder{}, mean +- std "
      "over {} partitions)",
      labels.encoder, labels.subgoal_encoder.empty() ? "" : ", UVD on " + labels.subgoal_encoder,
      spec.partitions);
  chart.y_label = "fraction";
  chart.groups = {"in-domain success", "in-domain completion", "out-of-domain success",
                  "out-of-domain completion"};
  const bool new_starts = spec.new_start_rollouts > 0;
  if (new_starts) {
    chart.groups.insert(chart.groups.end(), {"new states: in-domain completion",
                                             "new states: out-of-domain completion"});
  }
  int colour = 0;
  for (const SweepRow& row : rows) {
    report::BarSeries s;
    s.label = row.method;
    s.colour = report::palette(colour++);
    std::vector<const MeanStd*> values = {&row.id_success, &row.id_completion, &row.ood_success,
                                          &row.ood_completion};
    if (new_starts) values.insert(values.end(), {&row.id_new_completion, &row.ood_new_completion});
    for (const MeanStd* m : values) {
      s.values.push_back(m->mean);
      s.errors.push_back(m->std);
    }
    chart.series.push_back(s);
  }
  report::write_png(path, report::render_bar_chart(chart));
}

}  // namespace uvd::policy
