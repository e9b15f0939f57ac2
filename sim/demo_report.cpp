#include "sim/demo_report.h"

#include <cstdio>
#include <filesystem>
#include <string>

#include "daemon/core/decompose.h"
#include "daemon/encode/encoder.h"
#include "daemon/encode/pipeline.h"
#include "daemon/report/contact_sheet.h"
#include "daemon/report/decomposition_report.h"
#include "daemon/report/plot.h"
#include "proto_lcm/image_codec.h"

namespace uvd::sim {
namespace fs = std::filesystem;
namespace {

std::string frame_detail(int frame) {
  char text[64];
  std::snprintf(text, sizeof(text), "frame %d - %.2f s", frame, frame / kControlHz);
  return text;
}

// Top: the subgoals; bottom: the ground-truth completion frames, same tile size.
cv::Mat comparison_sheet(const Episode& demo, const std::vector<int>& subgoals) {
  report::ContactSheet top;
  top.title = "UVD subgoals (uvdd, pixel encoder)";
  top.columns = static_cast<int>(std::max<std::size_t>(subgoals.size(), demo.order.size()));
  top.tile_width = 224;
  for (std::size_t k = 0; k < subgoals.size(); ++k) {
    top.tiles.push_back({demo.frames.at(subgoals[k]), "g" + std::to_string(k),
                         frame_detail(subgoals[k]), report::palette(static_cast<int>(k))});
  }
  report::ContactSheet bottom;
  bottom.title = "Ground truth: first frame with each subtask complete";
  bottom.columns = top.columns;
  bottom.tile_width = 224;
  for (std::size_t k = 0; k < demo.order.size(); ++k) {
    const auto& c = demo.completion_steps[k];
    if (!c) continue;
    bottom.tiles.push_back({demo.frames.at(*c), subtask_name(demo.order[k]), frame_detail(*c),
                            cv::Scalar(60, 60, 60)});
  }
  std::vector<cv::Mat> parts = {report::render_contact_sheet(top)};
  if (!bottom.tiles.empty()) parts.push_back(report::render_contact_sheet(bottom));
  return report::stack_vertically(parts);
}

}  // namespace

DemoReportFiles write_demo_report(const Episode& demo, const std::vector<int>& subgoals,
                                  const std::string& dir) {
  auto encoder = encode::make_encoder("pixel");
  report::DecompositionReport r;
  // The frames as `uvd-sim record` sends them (JPEG) and uvdd decodes them.
  r.embeddings = encoder->encode(proto::as_on_the_wire(demo.frames));
  r.subgoals = subgoals;
  r.thumbnails = demo.frames;
  for (int t = 0; t < demo.size(); ++t) r.times.push_back(t / kControlHz);
  r.source = "uvd-sim demo " + format_task_order(demo.order) + " seed " + std::to_string(demo.seed);
  r.encoder = {
      {"name", encoder->name()}, {"dim", encoder->dim()}, {"fingerprint", encoder->fingerprint()}};
  r.extra = {{"ground_truth_completions", demo.completion_frames()},
             {"task_order", format_task_order(demo.order)}};
  DemoReportFiles files;
  files.offline_matches = decompose(r.embeddings, r.params) == subgoals;
  const report::ReportFiles written = report::write_decomposition_report(dir, r);
  files.curves_png = written.curves_png;
  files.subgoals_png = written.subgoals_png;
  files.comparison_png = (fs::path(dir) / "subgoals_vs_ground_truth.png").string();
  report::write_png(files.comparison_png, comparison_sheet(demo, subgoals));
  return files;
}

void write_reward_trace(const std::vector<RolloutStep>& steps,
                        const std::vector<std::pair<std::string, int>>& completions,
                        const std::string& path) {
  report::LinePlot plot;
  plot.title = "Rollout: UVD reward and normalised distance to the current subgoal";
  plot.x_label = "control step (15 Hz)";
  plot.y_label = "reward / distance";
  report::LineSeries reward{{}, {}, report::palette(0), "reward (total)"};
  report::LineSeries distance{{}, {}, report::palette(1), "normalised distance", 2.0, true};
  report::LineSeries goal{{}, {}, report::palette(2), "subgoal index", 2.0};
  for (const RolloutStep& s : steps) {
    reward.x.push_back(s.step);
    reward.y.push_back(s.goal_index ? s.reward : std::nan(""));
    distance.x.push_back(s.step);
    distance.y.push_back(s.goal_index ? s.normalized_distance : std::nan(""));
    goal.x.push_back(s.step);
    goal.y.push_back(s.goal_index ? *s.goal_index : std::nan(""));
    if (s.switched) {
      plot.vertical_lines.push_back({static_cast<double>(s.step), report::palette(2),
                                     "g" + std::to_string(s.next_goal_index.value_or(0)), true});
    }
  }
  for (const auto& [name, step] : completions) {
    plot.vertical_lines.push_back({static_cast<double>(step), cv::Scalar(40, 40, 40), name, false});
  }
  plot.series = {reward, distance, goal};
  plot.legend_columns = 3;
  report::write_png(path, report::render_line_plot(plot));
}

}  // namespace uvd::sim
