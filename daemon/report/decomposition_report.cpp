/// @file The decomposition report.

#include "daemon/report/decomposition_report.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "daemon/core/distance.h"
#include "daemon/report/contact_sheet.h"
#include "daemon/report/plot.h"

namespace uvd::report {
namespace {

std::string time_text(const DecompositionReport& r, int frame) {
  if (frame < static_cast<int>(r.times.size()) && r.times[static_cast<std::size_t>(frame)])
    return fmt::format("{:.2f} s", *r.times[static_cast<std::size_t>(frame)]);
  return "";
}

// Mixes a colour with white: lighter shades for the raw distances.
cv::Scalar lighter(const cv::Scalar& c, double amount) {
  return c * (1 - amount) + cv::Scalar::all(255 * amount);
}

}  // namespace

cv::Scalar subgoal_colour(std::size_t num_subgoals, std::size_t k) {
  return palette(static_cast<int>(num_subgoals - 1 - k));
}

cv::Mat render_decomposition_curves(const DecompositionReport& r) {
  const auto curves = decomposition_curves(r.embeddings, r.params, r.subgoals);
  LinePlot plot;
  const std::string encoder = r.encoder.is_object() && r.encoder.contains("name")
                                  ? r.encoder["name"].get<std::string>()
                                  : std::string("embeddings");
  plot.title =
      fmt::format("UVD decomposition: {} frames, {} subgoal{} ({}, m = {}, γ = {})",
                  r.embeddings.rows(), r.subgoals.size(), r.subgoals.size() == 1 ? "" : "s",
                  encoder, r.params.min_interval, r.params.gamma);
  plot.x_label = "frame index";
  plot.y_label = r.params.normalize ? "normalised embedding distance to the goal"
                                    : "embedding distance to the goal  ‖φ(oₜ) − φ(g)‖";
  plot.x_range =
      std::make_pair(0.0, static_cast<double>(std::max<Eigen::Index>(1, r.embeddings.rows() - 1)));
  plot.legend_columns = curves.size() > 8 ? 2 : 1;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const auto& c = curves[k];
    const cv::Scalar colour = palette(static_cast<int>(k));
    LineSeries raw;
    LineSeries smooth;
    // The raw distances, computed and normalised as the decomposition does.
    const int dim = static_cast<int>(r.embeddings.cols());
    const float* goal = r.embeddings.row(c.goal).data();
    const double first = distance(r.embeddings.row(c.lo).data(), goal, dim);
    const double scale = r.params.normalize && first > 0 ? first : 1.0;
    for (std::size_t i = 0; i < c.smoothed.size(); ++i) {
      const int t = c.lo + static_cast<int>(i);
      const double d = distance(r.embeddings.row(t).data(), goal, dim) / scale;
      raw.x.push_back(t);
      raw.y.push_back(d);
      smooth.x.push_back(t);
      smooth.y.push_back(c.smoothed[i]);
    }
    raw.colour = lighter(colour, 0.65);
    raw.width = 1.5;
    smooth.colour = colour;
    smooth.width = 3.0;
    smooth.label = fmt::format("iteration {}: goal = frame {}", k + 1, c.goal);
    plot.series.push_back(std::move(raw));
    plot.series.push_back(std::move(smooth));
    if (c.chosen) {
      const int i = *c.chosen - c.lo;
      if (i >= 0 && i < static_cast<int>(c.smoothed.size()))
        plot.markers.push_back(
            {static_cast<double>(*c.chosen), c.smoothed[static_cast<std::size_t>(i)], colour, ""});
    }
  }
  for (std::size_t k = 0; k < r.subgoals.size(); ++k)
    plot.vertical_lines.push_back(
        {static_cast<double>(r.subgoals[k]), cv::Scalar::all(40), fmt::format("g{}", k), true});
  LineSeries raw_key;  // legend key for the light lines
  raw_key.colour = cv::Scalar::all(170);
  raw_key.width = 1.5;
  raw_key.label = "raw (unsmoothed) distance";
  plot.series.push_back(raw_key);
  return render_line_plot(plot);
}

cv::Mat render_subgoal_sheet(const DecompositionReport& r) {
  if (r.thumbnails.empty()) throw std::invalid_argument("subgoal sheet: no frames kept");
  ContactSheet sheet;
  const std::string name = r.source.empty() ? std::string("the demonstration")
                                            : std::filesystem::path(r.source).filename().string();
  sheet.title = fmt::format("{} subgoal{} of {} ({} frames)", r.subgoals.size(),
                            r.subgoals.size() == 1 ? "" : "s", name, r.embeddings.rows());
  const auto budgets = uvd::budgets(r.subgoals);
  for (std::size_t k = 0; k < r.subgoals.size(); ++k) {
    const int frame = r.subgoals[k];
    SheetTile tile;
    if (frame < static_cast<int>(r.thumbnails.size()))
      tile.rgb = r.thumbnails[static_cast<std::size_t>(frame)];
    tile.caption = fmt::format("g{}  (budget {} frames)", k, budgets[k]);
    const std::string t = time_text(r, frame);
    tile.detail =
        t.empty() ? fmt::format("frame {}", frame) : fmt::format("frame {}  ·  t = {}", frame, t);
    tile.accent = subgoal_colour(r.subgoals.size(), k);
    sheet.tiles.push_back(std::move(tile));
  }
  return render_contact_sheet(sheet);
}

ReportFiles write_decomposition_report(const std::string& dir, const DecompositionReport& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(fmt::format("{}: cannot create directory ({})", dir, ec.message()));
  ReportFiles files;
  files.curves_png = (std::filesystem::path(dir) / "curves.png").string();
  write_png(files.curves_png, render_decomposition_curves(r));
  if (!r.thumbnails.empty()) {
    files.subgoals_png = (std::filesystem::path(dir) / "subgoals.png").string();
    write_png(files.subgoals_png, render_subgoal_sheet(r));
  }

  nlohmann::json json = r.extra.is_object() ? r.extra : nlohmann::json::object();
  json["source"] = r.source;
  json["encoder"] = r.encoder;
  json["num_frames"] = r.embeddings.rows();
  json["dim"] = r.embeddings.cols();
  json["params"] = {{"min_interval", r.params.min_interval},
                    {"gamma", r.params.gamma},
                    {"window", r.params.window ? nlohmann::json(*r.params.window) : nullptr},
                    {"normalize", r.params.normalize}};
  const auto budgets = uvd::budgets(r.subgoals);
  nlohmann::json subgoals = nlohmann::json::array();
  for (std::size_t k = 0; k < r.subgoals.size(); ++k) {
    const int frame = r.subgoals[k];
    nlohmann::json entry = {{"index", k}, {"frame", frame}, {"budget", budgets[k]}};
    if (frame < static_cast<int>(r.times.size()) && r.times[static_cast<std::size_t>(frame)])
      entry["time_s"] = *r.times[static_cast<std::size_t>(frame)];
    subgoals.push_back(entry);
  }
  json["subgoals"] = subgoals;
  nlohmann::json curves = nlohmann::json::array();
  for (const auto& c : decomposition_curves(r.embeddings, r.params, r.subgoals))
    curves.push_back({{"lo", c.lo},
                      {"goal", c.goal},
                      {"chosen", c.chosen ? nlohmann::json(*c.chosen) : nullptr},
                      {"smoothed", c.smoothed}});
  json["curves"] = curves;
  json["files"] = {{"curves", "curves.png"},
                   {"subgoals", files.subgoals_png.empty() ? nlohmann::json(nullptr)
                                                           : nlohmann::json("subgoals.png")}};
  files.report_json = (std::filesystem::path(dir) / "report.json").string();
  std::ofstream out(files.report_json);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", files.report_json));
  out << json.dump(2) << "\n";
  return files;
}

}  // namespace uvd::report
