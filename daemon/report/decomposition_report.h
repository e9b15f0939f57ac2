#pragma once
/// @file The decomposition report: curves.png (Fig. 3 of the paper), subgoals.png and
/// report.json for one demonstration.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/core/decompose.h"

namespace uvd::report {

/// What the report shows.
struct DecompositionReport {
  Embeddings embeddings;                     ///< L x D, the decomposed demonstration.
  DecomposeParams params;                    ///< Parameters used.
  std::vector<int> subgoals;                 ///< Result of decompose().
  std::vector<cv::Mat> thumbnails;           ///< RGB per frame (empty: no subgoals.png).
  std::vector<std::optional<double>> times;  ///< Per-frame seconds (may be empty).
  std::string source;                        ///< Video path or folder, for titles.
  nlohmann::json encoder;                    ///< Encoder identity (name, dim, fingerprint).
  nlohmann::json extra;                      ///< Merged into report.json (timings, fps...).
};

/// Paths written by write_decomposition_report(); subgoals_png is "" without thumbnails.
struct ReportFiles {
  std::string curves_png;    ///< The distance curves.
  std::string subgoals_png;  ///< The subgoal contact sheet.
  std::string report_json;   ///< Everything as JSON.
};

/// Colour of subgoal k of n: the colour of the iteration that had it as its goal (iteration
/// 1 is the last frame), so curves and contact sheet agree.
cv::Scalar subgoal_colour(std::size_t num_subgoals, std::size_t k);

/// Each iteration's smoothed distance curve (and the raw distances, lighter) against the
/// frame index; chosen maxima as dots, subgoals as dotted vertical lines. BGR.
cv::Mat render_decomposition_curves(const DecompositionReport& report);

/// The subgoal frames as a contact sheet, each labelled with its index, frame and time. BGR.
/// Throws std::invalid_argument without thumbnails.
cv::Mat render_subgoal_sheet(const DecompositionReport& report);

/// Writes curves.png, subgoals.png (if thumbnails are present) and report.json into `dir`
/// (created if needed). Throws std::runtime_error naming the file on write failures.
ReportFiles write_decomposition_report(const std::string& dir, const DecompositionReport& report);

}  // namespace uvd::report
